// SPDX-License-Identifier: BSD-3-Clause
#include "sensors/airspeed.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "validation/checks.hpp"

namespace apflight::sitl::sensors {

namespace {
using validation::positive;
}  // namespace

const char* airspeed_params_error(const AirspeedParams& p) {
  if (!positive(p.rate_hz) || p.rate_hz > 1e6) return "airspeed rate_hz must be in (0, 1e6]";
  if (!positive(p.air_density_kgpm3)) return "airspeed air density must be > 0";
  if (!std::isfinite(p.noise_pa) || p.noise_pa < 0.0 || !std::isfinite(p.offset_pa) ||
      !std::isfinite(p.lag_time_constant_s) || p.lag_time_constant_s < 0.0) {
    return "airspeed noise, offset and lag must be finite (noise and lag >= 0)";
  }
  return nullptr;
}

AirspeedSensor::AirspeedSensor(const AirspeedParams& params)
    : params_(airspeed_params_error(params) == nullptr ? params : AirspeedParams{}),
      rng_(params_.seed),
      clock_(params_.rate_hz) {}

std::optional<AirspeedSample> AirspeedSensor::update(std::uint64_t time_us, double air_speed_x_mps,
                                                     AirspeedFault fault) {
  if (!clock_.due(time_us)) return std::nullopt;
  const double v = std::isfinite(air_speed_x_mps) ? air_speed_x_mps : 0.0;
  const double rho = params_.air_density_kgpm3;
  const double dp_true = fault == AirspeedFault::kBlocked ? 0.0 : 0.5 * rho * v * std::fabs(v);
  const double dt_s = has_last_ ? 1e-6 * static_cast<double>(time_us - last_us_) : 0.0;
  const double tau = params_.lag_time_constant_s;
  lagged_pa_ = !has_last_ || tau <= 0.0
                   ? dp_true
                   : lagged_pa_ + (1.0 - std::exp(-dt_s / tau)) * (dp_true - lagged_pa_);
  last_us_ = time_us;
  const bool first = !has_last_;
  has_last_ = true;
  if (fault == AirspeedFault::kStuck && !first) {
    last_sample_.timestamp_us = time_us;
    return last_sample_;
  }
  AirspeedSample s;
  s.timestamp_us = time_us;
  s.differential_pressure_pa = lagged_pa_ + params_.offset_pa + rng_.normal() * params_.noise_pa;
  const double dp = s.differential_pressure_pa;
  s.indicated_airspeed_mps = std::copysign(std::sqrt(2.0 * std::fabs(dp) / rho), dp);
  if (fault == AirspeedFault::kNotFinite) {
    s.differential_pressure_pa = std::numeric_limits<double>::quiet_NaN();
    s.indicated_airspeed_mps = std::numeric_limits<double>::quiet_NaN();
  }
  last_sample_ = s;
  return s;
}

}  // namespace apflight::sitl::sensors
