// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Noise parameters of the SITL sensor models, with defaults and units. ideal() turns every
// stochastic term off (the models then output the truth, saturated and delayed as configured).
#include <Eigen/Core>

namespace apflight::sitl::sensors {

// Defaults: a MEMS IMU (ICM-42688 class) on a vibrating multirotor frame.
struct ImuNoise {
  double gyro_noise_density_radps_per_rthz = 3.5e-4;  // white; sigma = density * sqrt(rate)
  double accel_noise_density_mps2_per_rthz = 4.0e-3;
  double gyro_bias_random_walk_radps_per_rts = 3.0e-5;  // bias sigma grows as this * sqrt(t)
  double accel_bias_random_walk_mps2_per_rts = 6.0e-4;
  double gyro_turn_on_bias_sigma_radps = 3.0e-3;  // constant per power-up, drawn from the seed
  double accel_turn_on_bias_sigma_mps2 = 5.0e-2;
  static ImuNoise ideal() { return {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}; }
};

// Defaults: RTK fixed receiver. White errors on every published sample (1 sigma).
struct GnssNoise {
  double horizontal_position_sigma_m = 0.02;
  double vertical_position_sigma_m = 0.03;
  double velocity_sigma_mps = 0.05;
  static GnssNoise ideal() { return {0.0, 0.0, 0.0}; }
};

// Defaults: MS5611-class barometer.
struct BaroNoise {
  double height_sigma_m = 0.1;                 // white
  double drift_random_walk_m_per_rts = 0.005;  // slow drift: 0.3 m after an hour (1 sigma)
  static BaroNoise ideal() { return {0.0, 0.0}; }
};

struct MagNoise {
  double field_sigma_gauss = 0.004;  // white, per axis
  static MagNoise ideal() { return {0.0}; }
};

struct SensorNoise {
  ImuNoise imu;
  GnssNoise gnss;
  BaroNoise baro;
  MagNoise mag;
  static SensorNoise ideal() {
    return {ImuNoise::ideal(), GnssNoise::ideal(), BaroNoise::ideal(), MagNoise::ideal()};
  }
};

}  // namespace apflight::sitl::sensors
