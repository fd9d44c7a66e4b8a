// SPDX-License-Identifier: BSD-3-Clause
// The single benchmark binary: every library adds its BM_* sources with apflight_benchmark().
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
