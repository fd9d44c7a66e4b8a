// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Per-work-item run statistics: run count, run time, start latency, period jitter and misses.
//
// One thread writes (the item's queue); the status table and the status publisher read from
// other threads while it runs, so every field is a relaxed atomic: no torn values, no lock, no
// cost on x86-64 or aarch64 beyond a plain load/store.
#include <array>
#include <atomic>
#include <cstdint>

namespace apflight::wq {

// Counts of microsecond values in 8 us buckets from 0 to 8 ms, then one overflow bucket.
class MicrosHistogram {
 public:
  static constexpr int kBuckets = 1024;
  static constexpr uint32_t kBucketUs = 8;

  void add(uint64_t value_us) {
    const uint64_t b = value_us / kBucketUs;
    auto& c = counts_[b < kBuckets ? b : kBuckets];
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    if (value_us > max_us_.load(std::memory_order_relaxed))
      max_us_.store(value_us, std::memory_order_relaxed);
  }
  // The largest value added, exact (the buckets end at 8 ms).
  uint64_t max_us() const { return max_us_.load(std::memory_order_relaxed); }
  uint64_t total() const {
    uint64_t n = 0;
    for (const auto& c : counts_) n += c.load(std::memory_order_relaxed);
    return n;
  }
  // Upper edge of the bucket holding quantile q [us]; 0 when empty. A value in the overflow
  // bucket reports the histogram's end plus one bucket (8.2 ms: read it as "at least").
  double quantile_us(double q) const {
    const uint64_t n = total();
    if (n == 0) return 0.0;
    const double target = q * static_cast<double>(n);
    uint64_t acc = 0;
    for (int b = 0; b <= kBuckets; ++b) {
      acc += counts_[b].load(std::memory_order_relaxed);
      if (static_cast<double>(acc) >= target) return static_cast<double>((b + 1) * kBucketUs);
    }
    return static_cast<double>((kBuckets + 1) * kBucketUs);
  }

 private:
  std::array<std::atomic<uint32_t>, kBuckets + 1> counts_{};
  std::atomic<uint64_t> max_us_{0};
};

struct RunStats {
  std::atomic<uint64_t> runs{0};
  std::atomic<uint64_t> run_ns_total{0};
  std::atomic<uint64_t> run_ns_max{0};
  // Timer items: periods skipped because late. Items run on publish with a nominal period:
  // runs that ended more than one period after their input arrived.
  std::atomic<uint64_t> deadline_misses{0};
  std::atomic<uint64_t> coalesced{0};  // ScheduleNow while still pending (an input was skipped)
  std::atomic<uint64_t> first_start_us{0};
  std::atomic<uint64_t> last_start_us{0};
  MicrosHistogram latency;  // start minus due time (timer) or ready time (ScheduleNow)
  MicrosHistogram jitter;   // |start-to-start period - nominal period|, items with a nominal

  // One run that started at start_us, latency_us after it was due, and took run_ns.
  // nominal_period_us: the period the item should run at (0: none, no jitter recorded).
  void record_run(uint64_t start_us, uint64_t latency_us, uint64_t run_ns,
                  uint64_t nominal_period_us) {
    const uint64_t n = runs.load(std::memory_order_relaxed);
    const uint64_t prev_start = last_start_us.load(std::memory_order_relaxed);
    if (n == 0) {
      first_start_us.store(start_us, std::memory_order_relaxed);
    } else if (nominal_period_us > 0 && start_us >= prev_start) {
      const uint64_t period = start_us - prev_start;
      jitter.add(period > nominal_period_us ? period - nominal_period_us
                                            : nominal_period_us - period);
    }
    last_start_us.store(start_us, std::memory_order_relaxed);
    runs.store(n + 1, std::memory_order_relaxed);
    run_ns_total.store(run_ns_total.load(std::memory_order_relaxed) + run_ns,
                       std::memory_order_relaxed);
    if (run_ns > run_ns_max.load(std::memory_order_relaxed))
      run_ns_max.store(run_ns, std::memory_order_relaxed);
    latency.add(latency_us);
  }
  void add_deadline_misses(uint64_t n) {
    deadline_misses.store(deadline_misses.load(std::memory_order_relaxed) + n,
                          std::memory_order_relaxed);
  }
  double mean_run_us() const {
    const uint64_t n = runs.load(std::memory_order_relaxed);
    return n ? static_cast<double>(run_ns_total.load(std::memory_order_relaxed)) /
                   static_cast<double>(n) / 1000.0
             : 0.0;
  }
  double max_run_us() const {
    return static_cast<double>(run_ns_max.load(std::memory_order_relaxed)) / 1000.0;
  }
  // Runs per second between the first and the last start (0 before two runs).
  double measured_rate_hz() const {
    const uint64_t n = runs.load(std::memory_order_relaxed);
    const uint64_t span = last_start_us.load(std::memory_order_relaxed) -
                          first_start_us.load(std::memory_order_relaxed);
    return n >= 2 && span > 0 ? static_cast<double>(n - 1) * 1e6 / static_cast<double>(span) : 0.0;
  }
  double latency_quantile_us(double q) const { return latency.quantile_us(q); }
  double jitter_quantile_us(double q) const { return jitter.quantile_us(q); }
};

}  // namespace apflight::wq
