// SPDX-License-Identifier: BSD-3-Clause
#include "aero_estimator/cz_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::aero_estimator {

bool valid(const CzEstimatorParams& p) {
  return std::isfinite(p.sample_rate_hz) && std::isfinite(p.cutoff_hz) && p.sample_rate_hz > 0.0 &&
         p.cutoff_hz > 0.0 && p.cutoff_hz < 0.5 * p.sample_rate_hz &&
         std::isfinite(p.speed_offset_mps) && p.speed_offset_mps > 0.0 &&
         std::isfinite(p.cz_min_per_m) && std::isfinite(p.cz_max_per_m) &&
         p.cz_min_per_m < p.cz_max_per_m && std::isfinite(p.cz_initial_per_m) &&
         p.cz_initial_per_m >= p.cz_min_per_m && p.cz_initial_per_m <= p.cz_max_per_m;
}

CzEstimator::CzEstimator(const CzEstimatorParams& params)
    : params_(params), params_ok_(valid(params)) {
  if (params_ok_) lpf_.configure(params_.sample_rate_hz, params_.cutoff_hz);
  reset();
}

void CzEstimator::reset() {
  started_ = false;
  filtered_ = 0.0;
  // With invalid parameters the estimate stays at 0 (no aerodynamic force predicted).
  cz_ = params_ok_ ? params_.cz_initial_per_m : 0.0;
}

CzEstimate CzEstimator::update(double specific_force_bz_mps2, double airspeed_mps) {
  CzEstimate e;
  e.cz_per_m = cz_;
  if (!params_ok_) {
    e.params_invalid = true;
    return e;
  }
  if (!std::isfinite(specific_force_bz_mps2) || !std::isfinite(airspeed_mps) ||
      airspeed_mps < 0.0) {
    e.input_rejected = true;
    return e;
  }
  if (!started_) {
    lpf_.reset(specific_force_bz_mps2);
    started_ = true;
  }
  filtered_ = lpf_.apply(specific_force_bz_mps2);
  const double v0 = params_.speed_offset_mps;
  const double raw = filtered_ / (airspeed_mps * airspeed_mps + v0 * v0);
  cz_ = std::clamp(raw, params_.cz_min_per_m, params_.cz_max_per_m);
  e.clamped = raw != cz_;
  e.cz_per_m = cz_;
  return e;
}

}  // namespace apflight::aero_estimator
