#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Measures magex over 1, 2 and 3 MPI ranks on this machine (docs/distributed.md) and writes
# results/mpi-scaling/scaling.csv, quality.csv and docs/figures/mpi_scaling.png:
#   - training: episodes/s of `magex train` on lab_b (1 rank: a plain process; N ranks: one
#     learner and N-1 actors), and the trained model's greedy distance over Hungarian's;
#   - evaluation: wall time of one `magex eval` sweep, one thread per rank, and whether its
#     trials.csv is byte-identical to the single-process one.
# Usage: bench/mpi/scaling.sh [BUILD_DIR]   (default build-mpi); EPISODES=300 TRIALS=3.
set -euo pipefail
cd "$(dirname "$0")/../.."
B="${1:-build-mpi}/magex"
M="${MAPS:-../shared/maps}"
EPISODES="${EPISODES:-300}"
TRIALS="${TRIALS:-3}"
EVAL_TRIALS="${EVAL_TRIALS:-2}"
OUT="runs/mpi-scaling-$(date -u +%Y%m%d-%H%M%S)"
RES=results/mpi-scaling
MPIRUN="mpirun --allow-run-as-root --oversubscribe"
mkdir -p "$OUT" "$RES"

# launch RANKS ARGS...: a plain process for one rank, else mpirun; wall and CPU seconds (all
# ranks: mpirun waits for them) go to $OUT/time.
launch() {
  local n=$1
  shift
  if [[ $n -eq 1 ]]; then
    /usr/bin/time -o "$OUT/time" -f "%e %U %S" nice -n 5 "$B" "$@"
  else
    /usr/bin/time -o "$OUT/time" -f "%e %U %S" $MPIRUN -np "$n" nice -n 5 "$B" "$@"
  fi
}
wall_of() { awk '{ print $1 }' "$OUT/time"; }
cpu_of() { awk '{ printf "%.2f", $2 + $3 }' "$OUT/time"; }
# The largest CPU time of one rank (manifest.json's dispatch.rank_cpu_s; one process: all of it):
# about the wall time on idle cores, whatever else the machine runs.
max_rank_cpu() {
  local list
  list=$(tr -d ' \n' <"$1/manifest.json" | grep -o '"rank_cpu_s":\[[^]]*\]' | sed 's/.*\[//; s/\]//')
  if [[ -z $list ]]; then cpu_of; else echo "$list" | tr ',' '\n' | sort -g | tail -1; fi
}
load() { cut -d' ' -f1 /proc/loadavg; }
# Mean mean_distance of a planner in a trials.csv (column 2 planner, 8 mean_distance).
mean_of() { awk -F, -v p="$2" 'NR > 1 && $2 == p { s += $8; n++ } END { printf "%.4f", s / n }' "$1"; }

TRAIN=(train --map "$M/lab_b_scan.png" --crop --downsample 6 --episodes "$EPISODES" --seed 1 -q)
EVAL=(eval --map "$M/lab_f_scan.png" "$M/lab_b_scan.png" --crop --downsample 6 --agents 1-10
      --trials "$EVAL_TRIALS" --planners frontier,graph-frontier,hungarian,mtsp --no-wall-time
      --threads 1 -q)
QUALITY=(eval --map "$M/lab_b_scan.png" --crop --downsample 6 --agents 1-10 --trials "$TRIALS"
         --planners hungarian,magdqn --no-wall-time -q)

csv="$RES/scaling.csv"
quality="$RES/quality.csv"
echo "kind,ranks,wall_s,work,rate_per_s,speedup,cpu_s,max_rank_cpu_s,cpu_bound_speedup,identical_to_1_rank,load_1min_before" >"$csv"
echo "ranks,episodes,magdqn_distance,hungarian_distance,magdqn_over_hungarian,trials" >"$quality"

base_rate=""
base_cpu=""
for n in 1 2 3; do
  l=$(load)
  launch "$n" "${TRAIN[@]}" --out "$OUT/train-$n" >/dev/null
  wall=$(wall_of)
  rate=$(echo "$EPISODES / $wall" | bc -l)
  [[ -z $base_rate ]] && base_rate=$rate
  mc=$(max_rank_cpu "$OUT/train-$n")
  [[ -z $base_cpu ]] && base_cpu=$mc
  printf "train,%d,%.2f,%d,%.3f,%.3f,%s,%.2f,%.3f,,%s\n" "$n" "$wall" "$EPISODES" "$rate" \
    "$(echo "$rate / $base_rate" | bc -l)" "$(cpu_of)" "$mc" "$(echo "$base_cpu / $mc" | bc -l)" \
    "$l" >>"$csv"
  nice -n 5 "$B" "${QUALITY[@]}" --model "$OUT/train-$n/model.json" --out "$OUT/quality-$n" >/dev/null
  m=$(mean_of "$OUT/quality-$n/trials.csv" magdqn)
  h=$(mean_of "$OUT/quality-$n/trials.csv" hungarian)
  printf "%d,%d,%s,%s,%.4f,%d\n" "$n" "$EPISODES" "$m" "$h" "$(echo "$m / $h" | bc -l)" \
    "$TRIALS" >>"$quality"
  echo "train $n rank(s): ${wall}s, magdqn/hungarian $(echo "$m / $h" | bc -l)" >&2
done

base_wall=""
base_cpu=""
for n in 1 2 3; do
  l=$(load)
  launch "$n" "${EVAL[@]}" --out "$OUT/eval-$n" >/dev/null
  wall=$(wall_of)
  [[ -z $base_wall ]] && base_wall=$wall
  trials=$(($(wc -l <"$OUT/eval-$n/trials.csv") - 1))
  same=yes
  cmp -s "$OUT/eval-1/trials.csv" "$OUT/eval-$n/trials.csv" || same=no
  mc=$(max_rank_cpu "$OUT/eval-$n")
  [[ -z $base_cpu ]] && base_cpu=$mc
  printf "eval,%d,%.2f,%d,%.3f,%.3f,%s,%.2f,%.3f,%s,%s\n" "$n" "$wall" "$trials" \
    "$(echo "$trials / $wall" | bc -l)" "$(echo "$base_wall / $wall" | bc -l)" "$(cpu_of)" "$mc" \
    "$(echo "$base_cpu / $mc" | bc -l)" "$same" "$l" >>"$csv"
  echo "eval $n rank(s): ${wall}s, identical: $same" >&2
done

"$B" mpi-scaling --csv "$csv" --out docs/figures/mpi_scaling.png
cat "$csv" "$quality"
