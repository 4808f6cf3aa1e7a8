# SPDX-License-Identifier: MIT
# Entry points: `make demo` (set up, build, run the main job), `make test` (set up, build, run
# the tests). Both work on a fresh Debian machine as root.
BUILD_DIR ?= build/release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all setup build demo test test-all bench asan clean

all: build

setup:
	@bash scripts/setup.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DMAGEX_BUILD_TESTS=ON $(CMAKE_FLAGS)

build: setup $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j$(JOBS)

demo: build
	$(BUILD_DIR)/magex reproduce --quick --out runs/demo-$$(date -u +%Y%m%d-%H%M%S)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) -LE slow --timeout 600

test-all: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) --timeout 1800

bench: setup
	cmake -S . -B build/bench -DCMAKE_BUILD_TYPE=Release -DMAGEX_BUILD_BENCH=ON -DMAGEX_BUILD_TESTS=OFF
	cmake --build build/bench -j$(JOBS)
	@for b in build/bench/bench/magex_*_bench; do echo "== $$b"; $$b --benchmark_min_time=0.2; done

# The debug-asan suite (CMakePresets.json's preset of that name): Debug, address and
# undefined-behaviour sanitizers; any UBSan report fails (-fno-sanitize-recover=undefined,
# halt_on_error), LeakSanitizer runs with tests/lsan.supp. CI runs it after `make test`. It skips
# the tests labelled slow, as `make test` does, and the MPI tests (Mpi*: Open MPI's own
# allocations, in libmpi and the plugins it loads, show as leaks; `make test` runs them) and
# Reproduce.QuickRun* (the whole pipeline with its trainings, about 10 minutes under ASan; its
# parts are each tested under ASan, and `make test` runs it).
ASAN_ENV = ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp

asan: setup
	cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DMAGEX_SANITIZE=ON -DMAGEX_BUILD_TESTS=ON
	cmake --build build/asan -j$(JOBS)
	cd build/asan && $(ASAN_ENV) ctest --output-on-failure -j$(JOBS) -LE slow -E '^(Mpi|Reproduce\.QuickRun)' --timeout 1200

clean:
	rm -rf build

# libFuzzer smoke run (docs/testing.md): builds the fuzz targets with clang in build-fuzz and runs
# each for FUZZ_SECONDS; logs in build-fuzz/fuzz-<target>.log. Installs clang's runtime through
# MAGEX_SETUP_EXTRA, so the other targets never need clang.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = png pgm ros_yaml graph_json model trials_csv train_csv
.PHONY: fuzz
fuzz:
	@MAGEX_SETUP_EXTRA="clang libclang-rt-14-dev $(MAGEX_SETUP_EXTRA)" bash scripts/setup.sh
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
