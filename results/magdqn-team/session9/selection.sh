#!/bin/bash
# selection.sh OUT [eval options]: the session 9 selection set, starts neither Table I nor the
# validation sets use: 10 per map and team size 1-10, seed 2027, on the three paper maps.
# e.g. selection.sh OUT --planners hungarian;  selection.sh OUT --planners magdqn --model FILE
# Run from the repository root; MAGEX (default build/release/magex), M (default ../shared/maps).
set -euo pipefail
out=$1; shift
MAGEX=${MAGEX:-build/release/magex}; M=${M:-../shared/maps}
"$MAGEX" eval --map "$M/lab_f_scan.png" "$M/lab_b_scan.png" "$M/lab_intel.png" --crop \
  --downsample 6 --agents 1-10 --trials 10 --seed 2027 -q --out "$out" "$@"
