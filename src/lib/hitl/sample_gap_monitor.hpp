// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Watches the arrival of a sensor stream (the HITL link's IMU samples): how long since the
// last sample, which gaps were longer than gap_us (flagged) and lost_us (the stream is lost: the
// board's failsafe). A gap is counted once, when it ends or when it becomes a loss.
#include <cstdint>

namespace apflight::hitl {

enum class StreamState : uint8_t { kNoData, kFresh, kGap, kLost };
const char* to_string(StreamState s);

struct GapMonitorConfig {
  uint64_t gap_us = 20'000;
  uint64_t lost_us = 200'000;
  bool valid() const { return gap_us > 0 && lost_us > gap_us; }
};

struct GapStats {
  uint32_t gaps = 0;    // gaps longer than gap_us that ended (including those that were losses)
  uint32_t losses = 0;  // gaps that reached lost_us
  uint64_t longest_gap_us = 0;
};

class SampleGapMonitor {
 public:
  explicit SampleGapMonitor(const GapMonitorConfig& config) : config_(config) {}

  // A sample arrived at now_us; returns the state the stream was in until then.
  StreamState on_sample(uint64_t now_us);
  // The state at now_us (no sample). Returns true once when the stream becomes lost.
  StreamState check(uint64_t now_us, bool* became_lost = nullptr);
  const GapStats& stats() const { return stats_; }

 private:
  StreamState state_at(uint64_t now_us) const;

  GapMonitorConfig config_;
  uint64_t last_sample_us_ = 0;
  bool have_sample_ = false;
  bool loss_counted_ = false;  // the current gap already reached lost_us
  GapStats stats_;
};

}  // namespace apflight::hitl
