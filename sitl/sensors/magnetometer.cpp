// SPDX-License-Identifier: BSD-3-Clause
#include "sensors/magnetometer.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace apflight::sitl::sensors {

const char* mag_params_error(const MagParams& p) {
  if (!(std::isfinite(p.rate_hz) && p.rate_hz > 0.0 && p.rate_hz <= 1e6))
    return "mag rate_hz must be in (0, 1e6]";
  if (!p.earth_field_ned_gauss.allFinite() || !p.hard_iron_offset_b_gauss.allFinite()) {
    return "mag field vectors must be finite";
  }
  if (!(std::isfinite(p.noise.field_sigma_gauss) && p.noise.field_sigma_gauss >= 0.0)) {
    return "mag noise must be finite and >= 0";
  }
  return nullptr;
}

Magnetometer::Magnetometer(const MagParams& params)
    : params_(mag_params_error(params) == nullptr ? params : MagParams{}),
      rng_(params_.seed),
      clock_(params_.rate_hz) {}

std::optional<MagSample> Magnetometer::update(const VehicleTruth& truth) {
  if (!clock_.due(truth.time_us)) return std::nullopt;
  return measure(truth.time_us, truth.attitude_b_to_ned);
}

MagSample Magnetometer::measure(std::uint64_t time_us,
                                const Eigen::Quaterniond& attitude_b_to_ned) {
  const double n = attitude_b_to_ned.norm();
  const Eigen::Quaterniond q = std::isfinite(n) && n > 1e-9
                                   ? Eigen::Quaterniond(attitude_b_to_ned.coeffs() / n)
                                   : Eigen::Quaterniond::Identity();
  MagSample s;
  s.timestamp_us = time_us;
  s.field_b_gauss = q.conjugate() * params_.earth_field_ned_gauss +
                    params_.hard_iron_offset_b_gauss +
                    rng_.normal3(params_.noise.field_sigma_gauss);
  return s;
}

}  // namespace apflight::sitl::sensors
