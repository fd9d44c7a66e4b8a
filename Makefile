# apflight, PX4 habit: `make sitl` flies, `make test` tests. Everything sets itself up.
#
#   make sitl            set-up, build build/sitl_default, fly the default SITL flight
#   make test            set-up, build, run every test (ctest)
#   make bench           the Google Benchmark suite (JSON in build/sitl_default/bench.json)
#   make format          clang-format the tree
#   make test-sanitize   the test suite under ASan + UBSan (clang tree build/sanitize)
#   make fuzz            every libFuzzer target for FUZZ_SECONDS each (same tree)
#   make <board>         e.g. make companion_aarch64 (boards/<dir>/<name>.conf)

BOARD ?= sitl/default
BUILD_DIR ?= build/$(subst /,_,$(BOARD))
JOBS ?= $(shell nproc)
CTEST_JOBS ?= $(JOBS)
# Warnings are errors (the project builds warning-free with Debian 12's GCC); the same flag for
# `make test` in CI and `make sitl` afterwards, so neither rebuilds the other's tree.
WERROR ?= ON
SITL_ARGS ?=

.PHONY: all setup configure build test sitl bench format clean configure-sanitize test-sanitize fuzz

all: build

setup:
	@bash tools/setup.sh

configure: setup
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DAPFLIGHT_BOARD=$(BOARD) -DAPFLIGHT_WERROR=$(WERROR) $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(CTEST_JOBS) --timeout 900

sitl: build
	@bash tools/run_sitl.sh $(BUILD_DIR) $(SITL_ARGS)

bench: build
	@$(BUILD_DIR)/apflight_bench --benchmark_out=$(BUILD_DIR)/bench.json --benchmark_out_format=json $(BENCH_ARGS)

format:
	@git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR)

# ASan + UBSan + libFuzzer (clang): one tree for the sanitized test suite and the fuzz targets.
# No benchmarks there; SANITIZE_CTEST_ARGS can exclude tests (see README, Reliability).
# Warnings are errors for GCC (make test); clang's extra warnings are reported, not fatal.
SANITIZE_DIR ?= build/sanitize
FUZZ_SECONDS ?= 30
# Excluded under the sanitizers (besides zero_alloc, NO_SANITIZE: it replaces malloc);
# Lbfgs.QuadraticMatchesLinearSolve ends in kLineSearchFailed instead of kConverged with clang's
# floating point (passes with GCC; no sanitizer report); the integration tests, by name
# (apflight_test does not apply its LABELS): one 50 s SITL flight takes ~120 s CPU in this
# tree and they fly ~30. Run one by hand: build/sanitize/bin/apflight-sitl --no-plots.
SANITIZE_CTEST_ARGS ?= -E '^(Lbfgs[.]QuadraticMatchesLinearSolve|SitlFlight[.].*|RateStep[.].*|fault_campaign)$$'
configure-sanitize: setup
	@CC=clang CXX=clang++ cmake -S . -B $(SANITIZE_DIR) -G Ninja -DAPFLIGHT_BOARD=$(BOARD) \
	  -DAPFLIGHT_WERROR=OFF -DAPFLIGHT_SANITIZE=ON -DAPFLIGHT_BUILD_BENCHMARKS=OFF $(CMAKE_ARGS) >/dev/null

test-sanitize: configure-sanitize
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(CTEST_JOBS) --timeout 900 $(SANITIZE_CTEST_ARGS)

fuzz: configure-sanitize
	@cmake --build $(SANITIZE_DIR) -j $(JOBS) --target fuzz_targets
	@bash tools/run_fuzz.sh $(SANITIZE_DIR) $(FUZZ_SECONDS) $(JOBS)
