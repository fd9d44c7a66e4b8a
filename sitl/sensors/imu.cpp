// SPDX-License-Identifier: BSD-3-Clause
#include "sensors/imu.hpp"

#include <cmath>

#include "sensors/saturate.hpp"
#include "validation/checks.hpp"

namespace apflight::sitl::sensors {

namespace {
using validation::non_negative;
using validation::positive;
}  // namespace

const char* imu_params_error(const ImuParams& p) {
  if (!positive(p.rate_hz) || p.rate_hz > 1e6) return "imu rate_hz must be in (0, 1e6]";
  if (!positive(p.gyro_range_radps) || !positive(p.accel_range_mps2))
    return "imu ranges must be > 0";
  const ImuNoise& n = p.noise;
  for (double x : {n.gyro_noise_density_radps_per_rthz, n.accel_noise_density_mps2_per_rthz,
                   n.gyro_bias_random_walk_radps_per_rts, n.accel_bias_random_walk_mps2_per_rts,
                   n.gyro_turn_on_bias_sigma_radps, n.accel_turn_on_bias_sigma_mps2}) {
    if (!non_negative(x)) return "imu noise parameters must be finite and >= 0";
  }
  return nullptr;
}

Imu::Imu(const ImuParams& params)
    : params_(imu_params_error(params) == nullptr ? params : ImuParams{}),
      rng_(params_.seed),
      clock_(params_.rate_hz) {
  gyro_bias_ = rng_.normal3(params_.noise.gyro_turn_on_bias_sigma_radps);
  accel_bias_ = rng_.normal3(params_.noise.accel_turn_on_bias_sigma_mps2);
}

std::optional<ImuSample> Imu::update(const VehicleTruth& truth) {
  if (!clock_.due(truth.time_us)) return std::nullopt;
  return measure(truth.time_us, truth.specific_force_b_mps2, truth.body_rate_radps);
}

ImuSample Imu::measure(std::uint64_t time_us, const Eigen::Vector3d& specific_force_b_mps2,
                       const Eigen::Vector3d& body_rate_radps) {
  const ImuNoise& n = params_.noise;
  if (has_last_ && time_us > last_us_) {
    const double sqrt_dt = std::sqrt(1e-6 * static_cast<double>(time_us - last_us_));
    gyro_bias_ += rng_.normal3(n.gyro_bias_random_walk_radps_per_rts * sqrt_dt);
    accel_bias_ += rng_.normal3(n.accel_bias_random_walk_mps2_per_rts * sqrt_dt);
  }
  last_us_ = time_us;
  has_last_ = true;
  // White noise sampled at the output rate: sigma = density * sqrt(rate).
  const double sqrt_rate = std::sqrt(params_.rate_hz);
  ImuSample s;
  s.timestamp_us = time_us;
  s.gyro_b_radps = saturate(
      body_rate_radps + gyro_bias_ + rng_.normal3(n.gyro_noise_density_radps_per_rthz * sqrt_rate),
      params_.gyro_range_radps, &s.gyro_clipped);
  s.accel_b_mps2 = saturate(specific_force_b_mps2 + accel_bias_ +
                                rng_.normal3(n.accel_noise_density_mps2_per_rthz * sqrt_rate),
                            params_.accel_range_mps2, &s.accel_clipped);
  return s;
}

}  // namespace apflight::sitl::sensors
