#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Combines repeated runs of bench/mpi/scaling.sh (results/mpi-scaling/scaling-run*.csv and
# quality-run*.csv, copied there after each run) into scaling.csv and quality.csv: per kind and
# rank count, the median of each numeric column (the machine is shared, so single runs vary a
# lot); identical_to_1_rank is "yes" only if it was in every run. Then redraws docs/figures/mpi_scaling.png.
# Usage: bench/mpi/median.sh [BUILD_DIR]   (default build-mpi)
set -euo pipefail
cd "$(dirname "$0")/../.."
B="${1:-build-mpi}/magex"
RES=results/mpi-scaling

median_csv() {  # median_csv KEYS FILES...: group rows by the first KEYS columns
  local keys=$1
  shift
  awk -F, -v keys="$keys" '
    FNR == 1 { header = $0; next }
    {
      key = $1; for (i = 2; i <= keys; i++) key = key "," $i
      if (!(key in seen)) { seen[key] = 1; order[++n] = key }
      runs[key]++
      for (i = keys + 1; i <= NF; i++) value[key, i, runs[key]] = $i
      fields = NF
    }
    END {
      print header " (median of runs)"
      for (k = 1; k <= n; k++) {
        key = order[k]; line = key
        for (i = keys + 1; i <= fields; i++) {
          m = runs[key]; delete v; numeric = 1; all_yes = 1
          for (r = 1; r <= m; r++) {
            v[r] = value[key, i, r]
            if (v[r] !~ /^-?[0-9.]+$/) numeric = 0
            if (v[r] != "yes") all_yes = 0
          }
          if (numeric && m > 0) {
            for (a = 1; a <= m; a++) for (b = a + 1; b <= m; b++) if (v[b] < v[a]) { t = v[a]; v[a] = v[b]; v[b] = t }
            cell = (m % 2) ? v[(m + 1) / 2] : (v[m / 2] + v[m / 2 + 1]) / 2
          } else if (v[1] == "yes" || v[1] == "no") {
            cell = all_yes ? "yes" : "no"
          } else {
            cell = v[1]
          }
          line = line "," cell
        }
        print line
      }
    }' "$@"
}

median_csv 2 "$RES"/scaling-run*.csv | sed '1s/ (median of runs)//' >"$RES/scaling.csv"
median_csv 2 "$RES"/quality-run*.csv | sed '1s/ (median of runs)//' >"$RES/quality.csv"
"$B" mpi-scaling --csv "$RES/scaling.csv" --out docs/figures/mpi_scaling.png
cat "$RES/scaling.csv" "$RES/quality.csv"
