// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Deterministic truth generator + sensor synthesis for the EKF tests and benchmarks.
// Trajectory (NED, circle centre at the origin, radius 25 m):
//   [0, 3) s   at rest on the ground, thrust axis (body x) up
//   [3, 7) s   climb to 10 m; from 8 s a +-1.5 m altitude oscillation (period 15 s)
//   [5, 11) s  speed up along the circle to 12 m/s while pitching the thrust axis 75 deg
//              towards the flight direction and banking into the turn (tail-sitter level
//              flight: thrust axis mostly forward)
//   [55, 61) s slow down back to hover; hover until the end
// IMU samples are interval means (exact delta angle / dt, Simpson mean of the specific
// force), then bias (initial + random walk) and white noise are added.
#include <cstdint>
#include <deque>
#include <random>

#include "constants/constants.hpp"
#include "ekf/ekf.hpp"

namespace apflight::ekf::test {

struct TruthPoint {
  double t_s = 0.0;
  Eigen::Vector3d pos_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_ned_mps2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond att = Eigen::Quaterniond::Identity();
};

struct Trajectory {
  double radius_m = 25.0;
  double cruise_speed_mps = 12.0;
  double pitch_over_rad = 75.0 * 3.14159265358979323846 / 180.0;
  double gravity_mps2 = kGravity_mps2;
  TruthPoint at(double t_s) const;
  // Mean body rate over [t0, t1] (exact rotation between the end points).
  Eigen::Vector3d meanRate(double t0_s, double t1_s) const;
  Eigen::Vector3d specificForceBody(double t_s) const;
};

struct SimConfig {
  std::uint64_t seed = 1;
  double duration_s = 65.0;
  double imu_rate_hz = 400.0;
  // IMU errors (must match / be bounded by the filter's EkfConfig for consistency tests).
  double gyro_noise_radps_rthz = 3.0e-3;
  double accel_noise_mps2_rthz = 2.0e-2;
  double gyro_bias_rw_radps2_rthz = 5.0e-5;
  double accel_bias_rw_mps3_rthz = 2.0e-4;
  double gyro_bias_init_std_radps = 0.003;
  double accel_bias_init_std_mps2 = 0.1;
  // GNSS (RTK grade)
  double gnss_rate_hz = 10.0;
  double gnss_latency_s = 0.1;
  double gnss_pos_std_m = 0.02;
  double gnss_vel_std_mps = 0.05;
  Eigen::Vector3d gnss_lever_body_m = Eigen::Vector3d(0.15, 0.0, 0.05);
  double gnss_outage_start_s = -1.0;  // no GNSS delivered with validity in [start, end)
  double gnss_outage_end_s = -1.0;
  double gnss_spike_time_s = -1.0;  // the fix closest to this time gets a position spike
  double baro_step_time_s = -1.0;   // < 0: none; else the baro offset jumps by baro_step_m
  double baro_step_m = 0.0;
  double imu_bias_step_time_s = -1.0;  // < 0: none; else the IMU biases jump by these steps
  Eigen::Vector3d gyro_bias_step_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_step_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gnss_spike_m = Eigen::Vector3d(50.0, 0.0, 0.0);
  bool gnss_stamp_at_arrival = false;  // wrong time stamp (latency ignored)
  // Baro
  double baro_rate_hz = 50.0;
  double baro_noise_m = 0.1;
  double baro_bias_init_m = 3.0;
  double baro_bias_rw_mps_rthz = 1.0e-2;
  // Magnetometer
  double mag_rate_hz = 50.0;
  double mag_field_gauss = 0.5;
  double mag_noise_gauss = 0.005;
  double mag_declination_rad = 0.0;
  double mag_inclination_rad = 1.15;
  // A NaN IMU sample at this time (< 0: none).
  double imu_nan_time_s = -1.0;
};

// The EKF configuration that matches SimConfig's sensor models.
EkfConfig matchedEkfConfig(const SimConfig& sim);

// Steps the truth and feeds the filter: per IMU period, the sensor samples that have
// arrived by then are pushed, then Ekf::update() is called.
class Scenario {
 public:
  explicit Scenario(const SimConfig& config);
  // Returns false at the end of the scenario.
  bool step(Ekf& ekf);
  double timeS() const { return static_cast<double>(k_) / config_.imu_rate_hz; }
  const TruthPoint& truthNow() const { return truth_now_; }
  TruthPoint truthAt(double t_s) const { return traj_.at(t_s); }
  const Trajectory& trajectory() const { return traj_; }
  const SimConfig& config() const { return config_; }
  std::uint32_t gnssDelivered() const { return gnss_delivered_; }

 private:
  double gauss() { return normal_(rng_); }
  Eigen::Vector3d gauss3() { return Eigen::Vector3d(gauss(), gauss(), gauss()); }

  SimConfig config_;
  Trajectory traj_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::int64_t k_ = 0;
  TruthPoint truth_now_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  double baro_bias_m_ = 0.0;
  Eigen::Vector3d earth_field_ = Eigen::Vector3d::Zero();
  std::deque<std::pair<double, GnssSample>> gnss_in_flight_;  // (arrival time, sample)
  std::int64_t next_gnss_ = 0;
  std::int64_t next_baro_ = 0;
  std::int64_t next_mag_ = 0;
  std::uint32_t gnss_delivered_ = 0;
  bool spike_done_ = false;
  bool baro_step_done_ = false;
  bool imu_bias_step_done_ = false;
};

// Attitude error angle between two quaternions, rad.
double attitudeErrorRad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace apflight::ekf::test
