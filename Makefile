# SPDX-License-Identifier: BSD-3-Clause
# apflight, PX4 habit: `make sitl` flies, `make test` tests. Everything sets itself up.
#
#   make sitl            flight-only set-up, build the two programs it runs, fly the default flight
#   make test            full set-up (tests, benchmarks, CI), build everything, run every test
#   make bench           the Google Benchmark suite (JSON in build/sitl_default/bench.json)
#   make results         the cheap tables of docs/results.md (planner, benchmark, transitions), re-measured
#   make experiments     the paper's experiments (make results, then the wind maps) into docs/results
#   make format          clang-format the tree
#   make param-docs      docs/parameters.md from the module.yaml files
#   make test-sanitize   the test suite under ASan + UBSan (clang tree build/sanitize)
#   make fuzz            every libFuzzer target for FUZZ_SECONDS each (same tree)
#   make <board>         build a board and its image, e.g. make companion_aarch64 (boards/companion/aarch64.conf)

BOARD ?= sitl/default
BUILD_DIR ?= build/$(subst /,_,$(BOARD))
JOBS ?= $(shell nproc)
CTEST_JOBS ?= $(JOBS)
# Warnings are errors (the project builds warning-free with Debian 12's GCC); the same flag for
# `make test` in CI and `make sitl` afterwards, so neither rebuilds the other's tree.
WERROR ?= ON
SITL_ARGS ?=
BOARD_ARCH := $(shell sed -n 's/^CONFIG_BOARD_ARCH="\(.*\)"/\1/p' boards/$(BOARD).conf 2>/dev/null)
# Every boards/<dir>/<name>.conf is a `make <dir>_<name>` target.
BOARDS := $(patsubst boards/%.conf,%,$(wildcard boards/*/*.conf))
BOARD_TARGETS := $(subst /,_,$(BOARDS))
# `make test` also builds this board and runs its tests under qemu when the cross toolchain is
# installed (CI installs it: tools/setup.d/cross.sh).
CROSS_BOARD ?= companion/aarch64

# What `make sitl` builds: the SITL program and the ULog tool its figures are made with.
SITL_TARGETS := apflight_sitl apflight_ulog_tool

.PHONY: all setup setup-flight configure configure-sitl build test sitl bench results experiments param-docs format clean configure-sanitize test-sanitize fuzz $(BOARD_TARGETS)

all: build

setup:
	@APFLIGHT_BOARD_ARCH=$(BOARD_ARCH) bash tools/setup.sh test

setup-flight:
	@APFLIGHT_BOARD_ARCH=$(BOARD_ARCH) bash tools/setup.sh flight

# The tests are switched (back) on and the benchmarks reset to their per-board default, in case
# `make sitl` configured this tree first without them.
configure: setup
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DAPFLIGHT_BOARD=$(BOARD) -DAPFLIGHT_WERROR=$(WERROR) \
	  -DAPFLIGHT_BUILD_TESTS=ON -UAPFLIGHT_BUILD_BENCHMARKS $(CMAKE_ARGS) >/dev/null

# A new tree is configured without tests and benchmarks (GoogleTest and Google Benchmark are not
# installed by the flight set-up); a tree `make test` configured keeps them.
configure-sitl: setup-flight
	@if [ -f $(BUILD_DIR)/CMakeCache.txt ]; then lean=; else lean="-DAPFLIGHT_BUILD_TESTS=OFF -DAPFLIGHT_BUILD_BENCHMARKS=OFF"; fi; \
	  cmake -S . -B $(BUILD_DIR) -G Ninja -DAPFLIGHT_BOARD=$(BOARD) -DAPFLIGHT_WERROR=$(WERROR) $$lean $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(CTEST_JOBS) --timeout 900
ifeq ($(BOARD),sitl/default)
	@if command -v aarch64-linux-gnu-g++ >/dev/null 2>&1 && command -v qemu-aarch64 >/dev/null 2>&1; then \
	  echo "make test: cross stage, board $(CROSS_BOARD) under qemu"; \
	  $(MAKE) --no-print-directory test BOARD=$(CROSS_BOARD); \
	else \
	  echo "make test: no aarch64 cross toolchain, skipping the $(CROSS_BOARD) stage (APFLIGHT_CROSS=1 make setup installs it)"; \
	fi
endif

# make companion_aarch64: build the board and, for boards with an image, the Debian package and
# the tarball (build/companion_aarch64/apflight_*.deb, apflight-*.tar.gz).
define board_rule
$(subst /,_,$(1)):
	@$$(MAKE) --no-print-directory build BOARD=$(1)
	@if grep -q '^CONFIG_BOARD_PACKAGE=y' boards/$(1).conf; then \
	  cd build/$(subst /,_,$(1)) && cpack -G "DEB;TGZ" >/dev/null && ls -l $$$$PWD/apflight_*.deb $$$$PWD/apflight-*.tar.gz; fi
endef
$(foreach b,$(BOARDS),$(eval $(call board_rule,$(b))))

sitl: configure-sitl
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target $(SITL_TARGETS)
	@bash tools/run_sitl.sh $(BUILD_DIR) $(SITL_ARGS)

bench: build
	@$(BUILD_DIR)/apflight_bench --benchmark_out=$(BUILD_DIR)/bench.json --benchmark_out_format=json $(BENCH_ARGS)

# Each table in docs/results.md is written from its JSON in docs/results/ with the command and the
# commit that made it (tools/results_tables.py; `ctest -R docs_results_tables` checks they agree).
results: build
	@/usr/bin/python3 tools/results_tables.py plan --build $(BUILD_DIR)
	@$(BUILD_DIR)/bin/apflight-experiments benchmark --build $(BUILD_DIR) $(EXPERIMENTS_ARGS)
	@for a in phi_theory ma_bspline lyu_global; do $(BUILD_DIR)/bin/apflight-experiments transition --build $(BUILD_DIR) --airframe $$a $(EXPERIMENTS_ARGS) || exit 1; done
	@/usr/bin/python3 tools/results_tables.py write

experiments: results
	@for e in wind wind-circuits; do $(BUILD_DIR)/bin/apflight-experiments $$e --build $(BUILD_DIR) $(EXPERIMENTS_ARGS) || exit 1; done
	@$(BUILD_DIR)/bin/apflight-experiments airframes --build $(BUILD_DIR) --count 100 --seed 1 $(EXPERIMENTS_ARGS)
	@for b in 0.85 1.15; do $(BUILD_DIR)/bin/apflight-experiments airframes --build $(BUILD_DIR) --count 20 --seed 1 --mass-belief $$b --runs out/experiments/airframes_mass$$b $(EXPERIMENTS_ARGS) || exit 1; done

# docs/parameters.md from the module.yaml files (the build writes it into the build tree).
param-docs:
	@test -f $(BUILD_DIR)/CMakeCache.txt || { echo "no configured tree in $(BUILD_DIR): run make sitl or make build first" >&2; exit 1; }
	@cmake --build $(BUILD_DIR) --target apflight_param_gen && cp $(BUILD_DIR)/docs/parameters.md docs/parameters.md

format:
	@git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR)

# ASan + UBSan + libFuzzer (clang): one tree for the sanitized test suite and the fuzz targets.
# No benchmarks there; SANITIZE_CTEST_ARGS can exclude tests (see docs/reliability.md).
# Warnings are errors here as in the GCC trees (WERROR, default ON), clang's extra ones included.
SANITIZE_DIR ?= build/sanitize
FUZZ_SECONDS ?= 30
# Excluded under the sanitizers (besides zero_alloc, NO_SANITIZE: it replaces malloc): the
# integration tests (label integration: ~30 SITL flights, each ~120 s of CPU in this tree); the
# sanitized tree flies one whole circle instead (test sitl_flight_sanitized).
SANITIZE_CTEST_ARGS ?= -LE integration
# -O1, as the ASan documentation advises: it compiles this tree 0-33 % faster than -O3 (ekf.cpp
# 22 -> 18 s, tailsitter_mpc.cpp 21 -> 14 s) and keeps the checks.
configure-sanitize: setup
	@CC=clang CXX=clang++ cmake -S . -B $(SANITIZE_DIR) -G Ninja -DAPFLIGHT_BOARD=$(BOARD) \
	  -DCMAKE_C_FLAGS_RELEASE="-O1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
	  -DAPFLIGHT_WERROR=$(WERROR) -DAPFLIGHT_SANITIZE=ON -DAPFLIGHT_BUILD_BENCHMARKS=OFF $(CMAKE_ARGS) >/dev/null

test-sanitize: configure-sanitize
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(CTEST_JOBS) --timeout 900 $(SANITIZE_CTEST_ARGS)

fuzz: configure-sanitize
	@cmake --build $(SANITIZE_DIR) -j $(JOBS) --target fuzz_targets
	@bash tools/run_fuzz.sh $(SANITIZE_DIR) $(FUZZ_SECONDS) $(JOBS)
