// SPDX-License-Identifier: BSD-3-Clause
// BM_BusPublishCopy/<bytes>: one publish followed by one copy of the newest message, single
// thread. The issue target: <= 50 ns for 64 B.
#include <benchmark/benchmark.h>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"

namespace {

template <class M>
void publish_copy(benchmark::State& state) {
  apflight::bus::Publication<M> pub(0);
  apflight::bus::Subscription<M> sub(0);
  M in{}, out{};
  for (auto _ : state) {
    ++in.sequence;
    pub.publish(in);
    sub.copy(&out);
    benchmark::DoNotOptimize(out);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(sizeof(M)));
}

void BM_BusPublishCopy(benchmark::State& state) {
  if (state.range(0) == 64) {
    publish_copy<apflight::msg::BusTestSmall>(state);
  } else {
    publish_copy<apflight::msg::BusTestLarge>(state);
  }
}

}  // namespace

BENCHMARK(BM_BusPublishCopy)->Arg(64)->Arg(1024);
