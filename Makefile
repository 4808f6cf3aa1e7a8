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

asan: setup
	cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DMAGEX_SANITIZE=ON -DMAGEX_BUILD_TESTS=ON
	cmake --build build/asan -j$(JOBS)
	cd build/asan && LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --output-on-failure -j$(JOBS) -LE slow --timeout 1200

clean:
	rm -rf build
