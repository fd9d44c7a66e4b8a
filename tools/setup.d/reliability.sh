# SPDX-License-Identifier: BSD-3-Clause
# Reliability (sanitizers and fuzzing): clang with the compiler-rt runtimes (ASan, UBSan,
# libFuzzer) for `make test-sanitize` and `make fuzz`. Sourced by tools/setup.sh.
install_packages clang libclang-rt-14-dev
