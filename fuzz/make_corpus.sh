#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates the seed corpora fuzz/corpus/<target>/ with magex's own writers
# (fuzz/make_corpus.cpp, built with the fuzz targets in build-fuzz).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${FUZZ_BUILD:-$here/../build-fuzz}
cmake --build "$build" --target magex_fuzz_make_corpus
"$build/fuzz/magex_fuzz_make_corpus" "$here/corpus"
du -sh "$here/corpus"
