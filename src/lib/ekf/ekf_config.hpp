// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Configuration of the error-state EKF. Plain struct, SI units, documented defaults.
// Noise defaults are "in-flight effective" values for an ICM-42688-class MEMS IMU on a
// vibrating multirotor airframe: the datasheet densities (gyro 2.8 mdps/rtHz = 4.9e-5
// rad/s/rtHz, accel 70 ug/rtHz = 6.9e-4 m/s^2/rtHz) inflated ~60x / ~30x for vibration and
// aliasing, as is usual for flight EKF tuning.
#include <Eigen/Core>

#include "constants/constants.hpp"

namespace apflight::ekf {

struct EkfConfig {
  // --- physical constants -----------------------------------------------------------
  double gravity_mps2 = kGravity_mps2;  // +z (down) in NED

  // --- IMU noise (continuous-time spectral densities) -------------------------------
  double gyro_noise_radps_rthz = 3.0e-3;     // angle random walk
  double accel_noise_mps2_rthz = 2.0e-2;     // velocity random walk
  double gyro_bias_rw_radps2_rthz = 5.0e-5;  // gyro bias random walk
  double accel_bias_rw_mps3_rthz = 2.0e-4;   // accel bias random walk
  double baro_bias_rw_mps_rthz = 1.0e-2;     // baro offset drift (weather, temperature)

  // --- measurement noise ------------------------------------------------------------
  // GNSS: the receiver's reported accuracy is used, bounded below by these floors; when it
  // reports none (non-finite or <= 0) the fallback is used.
  double gnss_pos_std_floor_m = 0.01;
  double gnss_vel_std_floor_mps = 0.02;
  double gnss_pos_std_fallback_m = 2.5;
  double gnss_vel_std_fallback_mps = 0.5;
  Eigen::Vector3d gnss_antenna_pos_body_m = Eigen::Vector3d::Zero();  // lever arm IMU->antenna
  double baro_noise_m = 0.1;
  double mag_noise = 0.005;  // per axis, in the unit of MagSample::field_body (e.g. gauss)
  // Earth field direction (only the direction is used: heading fusion is scale-free).
  double mag_declination_rad = 0.0;   // east of true north positive
  double mag_inclination_rad = 1.15;  // down positive (~66 deg, mid northern latitudes)
  // Heading is not fused when the world-horizontal part of the measured field is below this
  // fraction of its magnitude (near magnetic poles / corrupted samples).
  double mag_min_horizontal_ratio = 0.1;

  // --- innovation gates: chi-square thresholds on the NIS r^T S^-1 r -----------------
  double gnss_pos_gate = 16.27;  // 3 dof, 99.9 %
  double gnss_vel_gate = 16.27;  // 3 dof, 99.9 %
  double baro_gate = 10.83;      // 1 dof, 99.9 %
  double mag_gate = 10.83;       // 1 dof, 99.9 %

  // --- innovation-driven bias adaptation ---------------------------------------------
  // The bias random walks above describe slow drift; a step (a knock, a temperature jump)
  // is far outside that model and would take minutes to learn. Each sensor's NIS per degree
  // of freedom averages 1 while the model holds. When the low-pass of the GNSS ones (time
  // constant bias_adapt_tau_s, each sample capped at bias_adapt_nis_cap) exceeds
  // bias_adapt_on (or the heading's does, GNSS above bias_adapt_off), the bias the heading
  // monitor points to (Ekf::update_bias_adaptation) gets the uncertainty of a step
  // (*_bias_step_std) and the extra random walks below until it falls below bias_adapt_off:
  // the covariance is inflated only while the data shows it is too small, so the filter stays
  // consistent in nominal flight.
  double bias_adapt_tau_s = 0.5;
  double bias_adapt_on = 2.5;
  double bias_adapt_off = 1.5;
  double bias_adapt_nis_cap = 5.0;
  double gyro_bias_step_std_radps = 0.05;  // ~3 deg/s
  double accel_bias_step_std_mps2 = 0.5;
  double gyro_bias_adapt_rw_radps2_rthz = 3.0e-2;
  double accel_bias_adapt_rw_mps3_rthz = 0.5;

  // --- accelerometer clipping ------------------------------------------------------------
  // A sample the IMU driver flags as clipped (some axis at its range) has a wrong specific
  // force, by up to the vibration amplitude: it is propagated with this velocity random walk
  // instead of accel_noise_mps2_rthz, so the GNSS corrections take over (as PX4's EKF2 does).
  double clipped_accel_noise_mps2_rthz = 1.0;
  double clipping_hold_s = 0.5;  // status().accel_clipping stays set this long after a clip

  // --- timing -----------------------------------------------------------------------
  // Fusion horizon: the filter runs this far behind the newest IMU sample so that every
  // measurement with latency <= fusion_delay_s is fused at its time of validity.
  double fusion_delay_s = 0.12;          // GNSS latency (~100 ms) + margin
  double imu_dt_max_s = 0.02;            // larger gaps are integrated with this dt (counted)
  double imu_dt_nominal_s = 0.0025;      // used for the very first sample only
  double max_measurement_late_s = 0.02;  // older than horizon by more -> rejected as stale
  double gnss_timeout_s = 1.0;           // no GNSS fused for longer -> dead reckoning
  double dead_reckoning_max_s = 10.0;    // dead reckoning longer -> position/velocity invalid
  double gnss_reset_timeout_s = 3.0;     // GNSS rejected for longer -> reset p, v to GNSS
  double baro_reset_timeout_s = 3.0;     // baro rejected for longer -> re-reference its offset
  // Pseudo position fusion of a held position while not GNSS aided (as in PX4's ECL):
  // weak in flight (bounds drift, keeps tilt observable), tight when on the ground.
  double fake_pos_interval_s = 0.2;
  double fake_pos_std_m = 10.0;
  double fake_pos_std_on_ground_m = 0.5;

  // --- static alignment ---------------------------------------------------------------
  int align_imu_samples = 80;  // averaged accel/gyro samples (0.2 s at 400 Hz)
  // Per sample (loose: vibration noise) and for the mean over the window (tight).
  double align_accel_tol_mps2 = 3.0;        // | |f| - g | above -> not at rest, restart
  double align_gyro_tol_radps = 0.5;        // |w| above -> not at rest, restart
  double align_mean_accel_tol_mps2 = 0.3;   // | |mean f| - g | above -> restart
  double align_mean_gyro_tol_radps = 0.05;  // |mean w| above -> restart

  // --- initial standard deviations ------------------------------------------------------
  double init_pos_std_m = 10.0;
  double init_vel_std_mps = 0.5;
  double init_tilt_std_rad = 0.035;  // 2 deg (accel bias vs tilt)
  double init_yaw_std_rad = 0.175;   // 10 deg (mag disturbance)
  double init_gyro_bias_std_radps = 0.005;
  double init_accel_bias_std_mps2 = 0.2;
  double init_baro_bias_std_m = 10.0;

  // --- validity thresholds (1-sigma) -------------------------------------------------
  double attitude_valid_std_rad = 0.175;  // 10 deg, worst axis
  double velocity_valid_std_mps = 1.0;
  double position_valid_std_m = 5.0;

  // --- output -----------------------------------------------------------------------
  double specific_force_lpf_hz = 30.0;  // first-order low-pass on the output; <= 0 disables
};

// Returns nullptr if the configuration is usable, otherwise a static description of the
// first problem found. Set-up code should refuse to start the estimator on an error.
const char* validate(const EkfConfig& config);

}  // namespace apflight::ekf
