#!/bin/bash
# validate.sh MODEL OUT: the two validation sets of sessions 4-6, starts Table I does not use:
# OUT/validation (10 starts per map and team size, seed 99) and OUT/validation77 (20, seed 77),
# then their pooled MAG-DQN / Hungarian ratios and failing cells (pooled.py).
# Run from the repository root; MAGEX (default build/release/magex), M (default ../shared/maps).
set -euo pipefail
model=$1; out=$2
MAGEX=${MAGEX:-build/release/magex}; M=${M:-../shared/maps}
here=$(dirname "$0")
for set in "99 10 validation" "77 20 validation77"; do
  read -r seed trials dir <<<"$set"
  "$MAGEX" eval --map "$M/lab_f_scan.png" "$M/lab_b_scan.png" "$M/lab_intel.png" --crop \
    --downsample 6 --planners hungarian,magdqn --model "$model" --agents 1-10 --trials "$trials" \
    --seed "$seed" -q --out "$out/$dir"
done
python3 "$here/pooled.py" "$out/validation" "$out/validation77"
