// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/sample_gap_monitor.hpp"

#include <algorithm>

namespace apflight::hitl {

const char* to_string(StreamState s) {
  switch (s) {
    case StreamState::kNoData: return "no data";
    case StreamState::kFresh: return "fresh";
    case StreamState::kGap: return "gap";
    case StreamState::kLost: return "lost";
  }
  return "?";
}

StreamState SampleGapMonitor::state_at(uint64_t now_us) const {
  if (!have_sample_) return StreamState::kNoData;
  const uint64_t age_us = now_us > last_sample_us_ ? now_us - last_sample_us_ : 0;
  if (age_us > config_.lost_us) return StreamState::kLost;
  if (age_us > config_.gap_us) return StreamState::kGap;
  return StreamState::kFresh;
}

StreamState SampleGapMonitor::on_sample(uint64_t now_us) {
  const StreamState before = state_at(now_us);
  if (have_sample_ && (before == StreamState::kGap || before == StreamState::kLost)) {
    ++stats_.gaps;
    stats_.longest_gap_us = std::max(stats_.longest_gap_us, now_us - last_sample_us_);
    if (before == StreamState::kLost && !loss_counted_) ++stats_.losses;
  }
  last_sample_us_ = std::max(last_sample_us_, now_us);
  have_sample_ = true;
  loss_counted_ = false;
  return before;
}

StreamState SampleGapMonitor::check(uint64_t now_us, bool* became_lost) {
  const StreamState s = state_at(now_us);
  const bool lost_now = s == StreamState::kLost && !loss_counted_;
  if (lost_now) {
    loss_counted_ = true;
    ++stats_.losses;
  }
  if (became_lost != nullptr) *became_lost = lost_now;
  return s;
}

}  // namespace apflight::hitl
