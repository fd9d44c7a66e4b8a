// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Error-state (multiplicative) EKF for a tail-sitter: IMU-driven strapdown prediction,
// GNSS position/velocity, barometric height and magnetic heading fusion.
//
// State: p, v (NED), q (body->world), gyro bias, accel bias, baro offset (16 error states).
// The baro offset is a state because a barometer's reference drifts (weather, temperature,
// prop-wash/ground effect) by metres per hour; without it the baro and RTK heights fight and
// the vertical solution during a GNSS outage inherits the whole offset.
//
// Latency: "fusion-time horizon". The filter (state + covariance) runs fusion_delay_s behind
// the newest IMU sample; IMU samples wait in a ring buffer until they are that old, then
// predict the filter. Every sensor sample waits in its own ring buffer and is fused when the
// horizon reaches its time of validity, so a GNSS fix with 100 ms latency is fused against
// the state of 100 ms ago. The current-time output is the horizon state propagated through
// the buffered IMU samples: incrementally on each sample, and exactly re-propagated (nominal
// state only, ~60 strapdown steps) whenever a fusion has corrected the horizon state.
//
// Call pattern (one thread): push*() for sensor samples as they arrive (they are only
// buffered), update() for every IMU sample (does all the work). No heap, no exceptions.
#include <cstddef>

#include "ekf/ekf_config.hpp"
#include "ekf/ekf_models.hpp"
#include "ekf/ekf_types.hpp"
#include "ekf/ring_buffer.hpp"

namespace apflight::ekf {

class Ekf {
 public:
  static constexpr std::size_t kImuBufferSize = 128;  // > fusion_delay_s / IMU period
  static constexpr std::size_t kGnssBufferSize = 16;
  static constexpr std::size_t kBaroBufferSize = 32;
  static constexpr std::size_t kMagBufferSize = 32;

  // An invalid configuration (see validate()) is replaced by the defaults; config_error()
  // then tells why. Set-up code should check it.
  explicit Ekf(const EkfConfig& config = EkfConfig{});

  // Back to the uninitialised state (alignment restarts with the next samples at rest).
  void reset();

  void update(const ImuSample& imu);
  void push_gnss(const GnssSample& sample);
  void push_baro(const BaroSample& sample);
  void push_mag(const MagSample& sample);
  // Landed / on the ground (from the commander). Only tightens the pseudo position fusion
  // used while no GNSS is available; the filter is otherwise unchanged. Default: false.
  void set_on_ground(bool on_ground) { on_ground_ = on_ground; }

  const EkfOutput& output() const { return output_; }
  const EkfStatus& status() const { return status_; }
  const EkfConfig& config() const { return config_; }
  const char* config_error() const { return config_error_; }

  // Filter state and covariance at the fusion horizon (time status().horizon_time_us).
  const NominalState& horizon_state() const { return state_; }
  const Covariance& covariance() const { return P_; }

 private:
  void accumulate_alignment(const ImuDelta& imu);
  void predict(const ImuDelta& imu);
  bool fuse_due_measurements();
  bool fuse_gnss(const GnssSample& sample);
  bool fuse_baro(const BaroSample& sample);
  void reopen_bias(int first_state, double std);
  bool fuse_mag(const MagSample& sample);
  void fuse_fake_position();
  template <int M>
  bool fuse(const Eigen::Matrix<double, M, kNumStates>& H, const Eigen::Matrix<double, M, 1>& r,
            const Eigen::Matrix<double, M, M>& R, double gate, FusionStats<M>* stats);
  void reset_position(const Eigen::Vector3d& pos_ned_m, const Eigen::Vector3d& var_m2);
  void reset_velocity(const Eigen::Vector3d& vel_ned_mps, const Eigen::Vector3d& var_m2ps2);
  void condition_covariance();
  Covariance initial_covariance() const;
  bool is_stale(std::uint64_t time_us) const;
  double seconds_since(std::uint64_t then_us) const;
  void update_status_flags();
  // Low-pass of one sensor's NIS per dof (see EkfConfig::bias_adapt_*).
  void monitor_innovation(double nis_per_dof, double* lpf, std::uint64_t* lpf_time_us);
  void update_bias_adaptation();
  EkfHealth health() const;
  void write_output(const ImuDelta& newest);

  EkfConfig config_;
  const char* config_error_ = nullptr;
  Eigen::Vector3d earth_field_dir_ned_ = Eigen::Vector3d::UnitX();

  NominalState state_;  // at the fusion horizon
  Covariance P_ = Covariance::Identity();
  NominalState output_state_;  // at the newest IMU sample
  EkfOutput output_;
  EkfStatus status_;

  RingBuffer<ImuDelta, kImuBufferSize> imu_buffer_;
  RingBuffer<GnssSample, kGnssBufferSize> gnss_buffer_;
  RingBuffer<BaroSample, kBaroBufferSize> baro_buffer_;
  RingBuffer<MagSample, kMagBufferSize> mag_buffer_;

  bool have_last_imu_ = false;
  std::uint64_t last_imu_time_us_ = 0;
  Eigen::Vector3d horizon_gyro_radps_ = Eigen::Vector3d::Zero();
  double horizon_dt_s_ = 0.0;

  // Static alignment accumulators.
  int align_count_ = 0;
  Eigen::Vector3d align_accel_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d align_gyro_sum_ = Eigen::Vector3d::Zero();
  bool have_align_mag_ = false;
  MagSample align_mag_;
  bool have_align_baro_ = false;
  BaroSample align_baro_;

  // GNSS aiding bookkeeping (horizon time).
  bool gnss_aligned_ = false;  // position/velocity reset to the first fix done
  std::uint64_t last_gnss_fused_us_ = 0;
  std::uint64_t last_gnss_pos_fused_us_ = 0;
  std::uint64_t last_baro_fused_us_ = 0;  // 0: no baro sample seen yet
  std::uint64_t last_gnss_vel_fused_us_ = 0;
  std::uint64_t last_fake_pos_us_ = 0;
  Eigen::Vector3d fake_pos_ned_m_ = Eigen::Vector3d::Zero();

  bool on_ground_ = false;
  bool lpf_initialised_ = false;
  Eigen::Vector3d specific_force_lpf_ = Eigen::Vector3d::Zero();
  std::uint64_t last_clip_us_ = 0;   // newest clipped IMU sample
  bool adapting_gyro_bias_ = false;  // while status_.bias_adapting: gyro, else accel bias
};

}  // namespace apflight::ekf
