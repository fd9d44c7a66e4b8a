// SPDX-License-Identifier: BSD-3-Clause
#include "sensors/gnss.hpp"

#include <algorithm>
#include <cmath>

#include "validation/checks.hpp"

namespace apflight::sitl::sensors {

namespace {
using validation::non_negative;
constexpr double kNoFixAccuracy = 1.0e4;
}  // namespace

const char* gnss_params_error(const GnssParams& p) {
  if (!(std::isfinite(p.rate_hz) && p.rate_hz > 0.0 && p.rate_hz <= 1000.0)) {
    return "gnss rate_hz must be in (0, 1000]";
  }
  if (!non_negative(p.latency_s) || p.latency_s > 10.0) return "gnss latency_s must be in [0, 10]";
  if (p.latency_s * p.rate_hz > Gnss::kMaxPending - 2) return "gnss latency_s * rate_hz too large";
  const GnssNoise& n = p.noise;
  if (!non_negative(n.horizontal_position_sigma_m) || !non_negative(n.vertical_position_sigma_m) ||
      !non_negative(n.velocity_sigma_mps)) {
    return "gnss noise parameters must be finite and >= 0";
  }
  return nullptr;
}

Gnss::Gnss(const GnssParams& params)
    : params_(gnss_params_error(params) == nullptr ? params : GnssParams{}),
      rng_(params_.seed),
      clock_(params_.rate_hz),
      latency_us_(static_cast<std::uint64_t>(std::llround(params_.latency_s * 1e6))) {}

std::optional<GnssSample> Gnss::update(const VehicleTruth& truth) {
  const std::uint64_t now = truth.time_us;
  if (clock_.due(now)) {
    GnssSample s;
    s.time_of_validity_us = now;
    s.timestamp_us = now + latency_us_;
    const GnssNoise& n = params_.noise;
    const bool fix =
        !outage_ && truth.position_ned_m.allFinite() && truth.velocity_ned_mps.allFinite();
    if (fix) {
      const bool degraded = degraded_std_m_ > 0.0;
      const double h_sigma = std::max(n.horizontal_position_sigma_m, degraded_std_m_);
      const double v_sigma = std::max(n.vertical_position_sigma_m, degraded_std_m_);
      s.position_ned_m =
          truth.position_ned_m +
          Eigen::Vector3d(rng_.normal(h_sigma), rng_.normal(h_sigma), rng_.normal(v_sigma));
      s.velocity_ned_mps = truth.velocity_ned_mps + rng_.normal3(n.velocity_sigma_mps);
      s.fix_type = degraded ? GnssFixType::kRtkFloat : params_.fix_type;
      s.satellites_used = params_.satellites_used;
      s.horizontal_accuracy_m = h_sigma;
      s.vertical_accuracy_m = v_sigma;
      s.speed_accuracy_mps = n.velocity_sigma_mps;
    } else {
      s.fix_type = GnssFixType::kNoFix;
      s.horizontal_accuracy_m = s.vertical_accuracy_m = s.speed_accuracy_mps = kNoFixAccuracy;
    }
    if (count_ == kMaxPending) {  // cannot happen with valid params; drop the oldest
      head_ = (head_ + 1) % kMaxPending;
      --count_;
    }
    pending_[static_cast<std::size_t>((head_ + count_) % kMaxPending)] = s;
    ++count_;
  }
  if (count_ > 0 && pending_[static_cast<std::size_t>(head_)].timestamp_us <= now) {
    GnssSample out = pending_[static_cast<std::size_t>(head_)];
    out.timestamp_us = now;  // = time_of_validity + latency when ticked on the microsecond grid
    head_ = (head_ + 1) % kMaxPending;
    --count_;
    return out;
  }
  return std::nullopt;
}

}  // namespace apflight::sitl::sensors
