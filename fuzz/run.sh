#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs one libFuzzer target: fuzz/run.sh TARGET SECONDS [extra libFuzzer flags...]
# TARGET is png, pgm, ros_yaml, graph_json, model or trials_csv. The seeds in fuzz/corpus/TARGET
# are read, never written; new inputs go to $FUZZ_BUILD/corpus/TARGET and crashing inputs to
# $FUZZ_BUILD/artifacts/TARGET/. Limits: 2048 MB of memory (so unbounded allocations are found)
# and 10 s per input (hangs).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${FUZZ_BUILD:-$here/../build-fuzz}
target=${1:?usage: fuzz/run.sh TARGET SECONDS [libFuzzer flags]}
seconds=${2:?usage: fuzz/run.sh TARGET SECONDS [libFuzzer flags]}
shift 2
binary=$build/fuzz/magex_fuzz_$target
if [[ ! -x $binary ]]; then
  echo "fuzz/run.sh: $binary not built (see docs/testing.md)" >&2
  exit 2
fi
mkdir -p "$build/corpus/$target" "$build/artifacts/$target" "$build/tmp"
# The targets' scratch folders (libFuzzer ends a run without atexit handlers) stay in the build.
export TMPDIR=$build/tmp
exec nice -n 10 "$binary" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
  -print_final_stats=1 -artifact_prefix="$build/artifacts/$target/" "$@" \
  "$build/corpus/$target" "$here/corpus/$target"
