#pragma once
// Per-work-item run statistics: run count, run time, start latency (jitter) and misses.
#include <array>
#include <cstdint>

namespace apflight::wq {

struct RunStats {
  static constexpr int kLatencyBuckets = 256;
  static constexpr uint32_t kLatencyBucketUs = 8;  // 0 .. 2 ms in 8 us buckets, then overflow

  uint64_t runs = 0;
  uint64_t run_ns_total = 0;
  uint64_t run_ns_max = 0;
  uint64_t deadline_misses = 0;  // interval items: periods skipped because the item was late
  uint64_t coalesced = 0;        // ScheduleNow while still pending (an input was skipped)
  std::array<uint32_t, kLatencyBuckets + 1> latency_hist{};  // start minus due time

  void record_run(uint64_t run_ns, uint64_t latency_us) {
    ++runs;
    run_ns_total += run_ns;
    if (run_ns > run_ns_max) run_ns_max = run_ns;
    const uint64_t b = latency_us / kLatencyBucketUs;
    ++latency_hist[b < kLatencyBuckets ? b : kLatencyBuckets];
  }
  double mean_run_us() const {
    return runs ? static_cast<double>(run_ns_total) / runs / 1000.0 : 0.0;
  }
  double max_run_us() const { return static_cast<double>(run_ns_max) / 1000.0; }
  // Upper edge of the bucket holding quantile q of the start latency [us].
  double latency_quantile_us(double q) const {
    uint64_t total = 0;
    for (uint32_t c : latency_hist) total += c;
    if (total == 0) return 0.0;
    const double target = q * static_cast<double>(total);
    uint64_t acc = 0;
    for (int b = 0; b <= kLatencyBuckets; ++b) {
      acc += latency_hist[b];
      if (static_cast<double>(acc) >= target)
        return static_cast<double>((b + 1) * kLatencyBucketUs);
    }
    return static_cast<double>((kLatencyBuckets + 1) * kLatencyBucketUs);
  }
};

}  // namespace apflight::wq
