// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Inputs, state, output and status of the error-state EKF.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace apflight::ekf {

// Error-state layout: [dp(3) dv(3) dtheta(3) dbg(3) dba(3) dbaro(1)].
// dtheta is a world-frame rotation error: R_true = Exp(dtheta) * R_est.
inline constexpr int kNumStates = 16;
inline constexpr int kPos = 0;
inline constexpr int kVel = 3;
inline constexpr int kAtt = 6;
inline constexpr int kGyroBias = 9;
inline constexpr int kAccelBias = 12;
inline constexpr int kBaroBias = 15;

using StateVector = Eigen::Matrix<double, kNumStates, 1>;
using Covariance = Eigen::Matrix<double, kNumStates, kNumStates>;

// One IMU sample, body frame. The values are the MEAN over the interval ending at time_us
// (the usual output of a delta-angle/delta-velocity integrating IMU driver).
struct ImuSample {
  std::uint64_t time_us = 0;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // specific force
  bool accel_clipped = false;  // some accelerometer axis at its range (driver's clip flag)
};

// GNSS fix in the local NED frame (the caller converts lat/lon/alt to the local origin).
// time_us is the time of validity (not the arrival time). Non-finite pos or vel parts are
// skipped (counted); a non-finite or non-positive std falls back to the configured default.
struct GnssSample {
  std::uint64_t time_us = 0;
  Eigen::Vector3d pos_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d pos_std_m = Eigen::Vector3d::Constant(-1.0);    // per NED axis
  Eigen::Vector3d vel_std_mps = Eigen::Vector3d::Constant(-1.0);  // per NED axis
};

// Barometric height, up positive, relative to an arbitrary (drifting) reference.
struct BaroSample {
  std::uint64_t time_us = 0;
  double height_m = 0.0;
};

// Calibrated (hard/soft iron removed) magnetic field in the body frame, any unit.
struct MagSample {
  std::uint64_t time_us = 0;
  Eigen::Vector3d field_body = Eigen::Vector3d::Zero();
};

struct NominalState {
  Eigen::Vector3d pos_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond att = Eigen::Quaterniond::Identity();  // body -> world (NED)
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  double baro_bias_m = 0.0;  // baro height = -pos_z + baro_bias
};

// Estimate at the time of the newest IMU sample.
struct EkfOutput {
  std::uint64_t time_us = 0;
  Eigen::Vector3d pos_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond att = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_body_radps = Eigen::Vector3d::Zero();           // bias corrected
  Eigen::Vector3d specific_force_body_mps2 = Eigen::Vector3d::Zero();  // bias corrected, LPF
  // 1-sigma from the covariance at the fusion horizon (fusion_delay_s behind time_us).
  Eigen::Vector3d pos_std_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_std_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d att_std_rad = Eigen::Vector3d::Zero();  // about world N, E, D axes
};

template <int M>
struct FusionStats {
  std::uint32_t accepted = 0;
  std::uint32_t rejected = 0;  // failed the chi-square gate
  std::uint32_t invalid = 0;   // non-finite / unusable sample
  std::uint32_t stale = 0;     // arrived after the fusion horizon had passed its time
  Eigen::Matrix<double, M, 1> innovation = Eigen::Matrix<double, M, 1>::Zero();
  Eigen::Matrix<double, M, 1> innovation_var = Eigen::Matrix<double, M, 1>::Zero();
  double test_ratio = 0.0;  // NIS / gate of the latest sample; > 1 means rejected
  // Low-pass (EkfConfig::bias_adapt_tau_s) of the NIS per dof of the gated samples, each
  // capped at bias_adapt_nis_cap: ~1 while the filter's model holds.
  double nis_lpf = 1.0;
  std::uint64_t nis_lpf_time_us = 0;  // horizon time of its last update (0: none yet)
};

// Summary of the filter's state for the commander and the log, in increasing severity.
enum class EkfHealth : std::uint8_t {
  kOk = 0,        // aided, every sensor fused, model consistent
  kDegraded = 1,  // valid, but a sensor is being rejected, the IMU clips, the bias model is
                  // being adapted or the filter dead-reckons
  kInvalid = 2,   // not initialised, or position/velocity/attitude not valid
};

struct EkfStatus {
  bool initialized = false;
  bool attitude_valid = false;
  bool velocity_valid = false;
  bool position_valid = false;
  // GNSS missing (not fused) for more than gnss_timeout_s but less than
  // dead_reckoning_max_s: position/velocity come from the IMU alone and stay valid.
  bool dead_reckoning = false;
  double time_since_gnss_s = 0.0;  // at the fusion horizon; large if never fused
  std::uint64_t horizon_time_us = 0;

  FusionStats<3> gnss_pos;
  FusionStats<3> gnss_vel;
  FusionStats<1> baro;
  FusionStats<1> mag;
  std::uint32_t gnss_resets = 0;       // p/v reset to GNSS (first fix or after long rejection)
  std::uint32_t baro_resets = 0;       // baro offset re-referenced after long rejection
  std::uint32_t fake_pos_fusions = 0;  // pseudo position fusions while not GNSS aided
  std::uint32_t imu_rejected_nan = 0;
  std::uint32_t imu_rejected_time = 0;  // non-increasing time stamp
  std::uint32_t imu_dt_clamped = 0;
  std::uint32_t buffer_overflows = 0;   // measurement dropped because its buffer was full
  std::uint32_t covariance_fixes = 0;   // floors/ceilings applied
  std::uint32_t covariance_resets = 0;  // non-finite covariance -> reinitialised
  std::uint32_t numeric_errors = 0;     // update skipped (singular S, non-finite correction)

  // Innovation-driven bias adaptation (EkfConfig::bias_adapt_*).
  double innovation_nis_lpf = 1.0;     // worst sensor's FusionStats::nis_lpf
  bool bias_adapting = false;          // the extra bias random walks are applied
  std::uint32_t bias_adaptations = 0;  // times adaptation switched on
  // Accelerometer clipping (ImuSample::accel_clipped).
  std::uint32_t accel_clipped = 0;  // clipped samples
  bool accel_clipping = false;      // a clipped sample within clipping_hold_s
  EkfHealth health = EkfHealth::kInvalid;
};

}  // namespace apflight::ekf
