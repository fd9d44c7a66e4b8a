# apflight, PX4 habit: `make sitl` flies, `make test` tests. Everything sets itself up.
#
#   make sitl            set-up, build build/sitl_default, fly the default SITL flight
#   make test            set-up, build, run every test (ctest)
#   make bench           the Google Benchmark suite (JSON in build/sitl_default/bench.json)
#   make format          clang-format the tree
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

.PHONY: all setup configure build test sitl bench format clean $(BOARD_TARGETS)

all: build

setup:
	@APFLIGHT_BOARD_ARCH=$(BOARD_ARCH) bash tools/setup.sh

configure: setup
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DAPFLIGHT_BOARD=$(BOARD) -DAPFLIGHT_WERROR=$(WERROR) $(CMAKE_ARGS) >/dev/null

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

sitl: build
	@bash tools/run_sitl.sh $(BUILD_DIR) $(SITL_ARGS)

bench: build
	@$(BUILD_DIR)/apflight_bench --benchmark_out=$(BUILD_DIR)/bench.json --benchmark_out_format=json $(BENCH_ARGS)

format:
	@git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR)
