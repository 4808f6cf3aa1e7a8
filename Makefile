# SPDX-License-Identifier: MIT
# Entry points: `make demo` (set up, build, run the main job), `make test` (set up, build, run
# the tests). Both work on a fresh Debian machine as root. What each test target runs, the test
# labels and the format check: docs/testing.md.
BUILD_DIR ?= build/release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all setup build demo test test-slow test-all bench asan format-check format format-base clean

all: build

setup:
	@bash scripts/setup.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DMAGEX_BUILD_TESTS=ON -DMAGEX_UNITY=ON $(CMAKE_FLAGS)

build: setup $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j$(JOBS)

demo: build
	$(BUILD_DIR)/magex reproduce --quick --out runs/demo-$$(date -u +%Y%m%d-%H%M%S)

# The Release suite without the tests labelled slow (tests/CMakeLists.txt lists them);
# test-slow runs only those, test-all every test.
test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) -LE slow --timeout 600

test-slow: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) -L slow --timeout 1800

test-all: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) --timeout 1800

# Without the Python module, so the benchmarked libraries are not position independent, as when
# bench/baselines were recorded.
bench: setup
	cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DMAGEX_BUILD_BENCH=ON -DMAGEX_BUILD_TESTS=OFF \
	  -DMAGEX_BUILD_PYTHON=OFF
	cmake --build build/bench -j$(JOBS)
	@for b in build/bench/bench/magex_*_bench; do echo "== $$b"; $$b --benchmark_min_time=0.2; done

# The sanitizer suite (CMakePresets.json's debug-asan preset): Debug, address and
# undefined-behaviour sanitizers; any UBSan report fails (-fno-sanitize-recover=undefined,
# halt_on_error), LeakSanitizer runs with tests/lsan.supp. CI runs it after `make test`. It
# builds and runs the module tests only (ASAN_SKIP_MODULES=cli: not the program nor its tests,
# which `make test` runs; `make asan ASAN_SKIP_MODULES=` builds and runs them too), and skips the
# tests labelled slow (`make test-slow` runs them) and mpi (Open MPI's own allocations, in libmpi
# and the plugins it loads, show as leaks). Built with clang as a unity build, which compiles
# these files faster than GCC's Debug build (docs/testing.md); setup installs clang for it.
ASAN_SKIP_MODULES ?= cli
ASAN_SETUP_EXTRA = clang libclang-rt-14-dev
ASAN_ENV = ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp

asan:
	@MAGEX_SETUP_EXTRA="$(ASAN_SETUP_EXTRA) $(MAGEX_SETUP_EXTRA)" bash scripts/setup.sh
	cmake -S . -B build/asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DMAGEX_SANITIZE=ON \
	  -DMAGEX_BUILD_TESTS=ON -DMAGEX_UNITY=ON -DMAGEX_SKIP_TEST_MODULES="$(ASAN_SKIP_MODULES)"
	cmake --build build/asan -j$(JOBS) --target magex_tests
	cd build/asan && $(ASAN_ENV) ctest --output-on-failure -j$(JOBS) -LE '^(slow|mpi)$$' --timeout 1200

# The format check (.ci/format-check): clang-format 14 on the C++ lines changed since
# .ci/format-base (or FORMAT_BASE=<commit or ref>); `make format` rewrites those lines in the
# working tree (stage or commit first), `make format-base` moves the base to HEAD.
format-check:
	@bash .ci/format-check

format:
	@bash .ci/format-check --fix

format-base:
	@sed -i -E 's/^[0-9a-f]{40}$$/'"$$(git rev-parse HEAD)"'/' .ci/format-base
	@echo "format-base: .ci/format-base is now $$(git rev-parse --short=12 HEAD); commit it"

clean:
	rm -rf build

# libFuzzer smoke run (docs/testing.md): builds the fuzz targets with clang in build-fuzz and runs
# each for FUZZ_SECONDS; logs in build-fuzz/fuzz-<target>.log. Installs clang's runtime through
# MAGEX_SETUP_EXTRA, as `make asan` does; `make test` never needs clang.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = png pgm ros_yaml graph_json model trials_csv train_csv
.PHONY: fuzz
fuzz:
	@MAGEX_SETUP_EXTRA="$(ASAN_SETUP_EXTRA) $(MAGEX_SETUP_EXTRA)" bash scripts/setup.sh
	cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMAGEX_BUILD_FUZZ=ON -DMAGEX_BUILD_TESTS=OFF
	cmake --build build-fuzz -j$(JOBS) --target $(addprefix magex_fuzz_,$(FUZZ_TARGETS))
	@for t in $(FUZZ_TARGETS); do \
	  echo "== fuzz $$t: $(FUZZ_SECONDS) s"; \
	  if ! fuzz/run.sh $$t $(FUZZ_SECONDS) > build-fuzz/fuzz-$$t.log 2>&1; then \
	    tail -n 40 build-fuzz/fuzz-$$t.log; echo "fuzz: $$t failed, see build-fuzz/fuzz-$$t.log"; \
	    exit 1; fi; \
	  grep -E 'DONE' build-fuzz/fuzz-$$t.log | tail -n 1; \
	done
