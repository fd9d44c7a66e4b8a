// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Magnetometer model: the earth field (NED, a parameter) rotated into B, plus a constant
// hard-iron offset and white noise. Deterministic for a seed.
#include <Eigen/Core>

#include <cstdint>
#include <optional>

#include "sensors/gaussian_rng.hpp"
#include "sensors/sample_clock.hpp"
#include "sensors/sensor_noise.hpp"
#include "sensors/vehicle_truth.hpp"

namespace apflight::sitl::sensors {

struct MagParams {
  double rate_hz = 50.0;
  // Earth field at the flying site, gauss (default: mid-latitude Europe, 0.48 G, 63 deg dip).
  Eigen::Vector3d earth_field_ned_gauss = Eigen::Vector3d(0.216, 0.008, 0.428);
  Eigen::Vector3d hard_iron_offset_b_gauss = Eigen::Vector3d::Zero();
  MagNoise noise;
  std::uint64_t seed = 4;
};

const char* mag_params_error(const MagParams& params);

struct MagSample {
  std::uint64_t timestamp_us = 0;
  Eigen::Vector3d field_b_gauss = Eigen::Vector3d::Zero();
};

class Magnetometer {
 public:
  explicit Magnetometer(const MagParams& params);  // invalid params -> defaults

  std::optional<MagSample> update(const VehicleTruth& truth);
  MagSample measure(std::uint64_t time_us, const Eigen::Quaterniond& attitude_b_to_ned);

 private:
  MagParams params_;
  GaussianRng rng_;
  SampleClock clock_;
};

}  // namespace apflight::sitl::sensors
