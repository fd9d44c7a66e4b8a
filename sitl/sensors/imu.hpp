// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// IMU model: gyro + accelerometer = truth + constant turn-on bias + random-walk bias + white
// noise, saturated per axis. Deterministic for a seed. update() is allocation-free.
#include <Eigen/Core>

#include <cstdint>
#include <optional>

#include "sensors/gaussian_rng.hpp"
#include "sensors/sample_clock.hpp"
#include "sensors/sensor_noise.hpp"
#include "sensors/vehicle_truth.hpp"

namespace apflight::sitl::sensors {

struct ImuParams {
  double rate_hz = 400.0;
  double gyro_range_radps = 34.906585;  // +-2000 deg/s
  double accel_range_mps2 = 156.9064;   // +-16 g
  ImuNoise noise;
  std::uint64_t seed = 1;
};

// nullptr if usable, else a static description of the first problem.
const char* imu_params_error(const ImuParams& params);

struct ImuSample {
  std::uint64_t timestamp_us = 0;
  Eigen::Vector3d gyro_b_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_b_mps2 = Eigen::Vector3d::Zero();  // specific force
  bool gyro_clipped = false;  // some axis at the range limit (or a non-finite truth)
  bool accel_clipped = false;
};

class Imu {
 public:
  // Invalid params are replaced by the defaults (check imu_params_error first).
  explicit Imu(const ImuParams& params);

  // A sample when one is due at truth.time_us (rate_hz grid), else nothing.
  std::optional<ImuSample> update(const VehicleTruth& truth);
  // A sample now, regardless of the schedule.
  ImuSample measure(std::uint64_t time_us, const Eigen::Vector3d& specific_force_b_mps2,
                    const Eigen::Vector3d& body_rate_radps);

  const Eigen::Vector3d& gyro_bias_radps() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias_mps2() const { return accel_bias_; }
  const ImuParams& params() const { return params_; }

 private:
  ImuParams params_;
  GaussianRng rng_;
  SampleClock clock_;
  Eigen::Vector3d gyro_bias_;
  Eigen::Vector3d accel_bias_;
  std::uint64_t last_us_ = 0;
  bool has_last_ = false;
};

}  // namespace apflight::sitl::sensors
