// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Onboard horizontal wind from the slip ball, without an airspeed sensor (a pitot is optional).
//
// A wing in sideslip feels a side force against the air-relative velocity along its span, so the
// accelerometer's lateral specific force (the rotors thrust along x_b only) is, to first order,
//   f_y = -k V_a v_a,y,   v_a = R^T (v - w),   V_a = |v_a|,
// with k = 0.5 rho S |C_Y,beta| / m > 0 [1/m] a property of the airframe the filter is not told.
// The filter's state is (w_N, w_E, ln k, b_y), b_y the accelerometer's lateral bias that the
// navigation filter leaves (a body-fixed offset a wind would otherwise absorb): every sample
// constrains the wind along the span y_b, and as y_b sweeps the horizon in turns both horizontal
// components become observable and separate from the body-fixed bias. Its fixed
// point does not depend on k: it is the wind at which the vehicle, coordinated with the estimate,
// feels no side force (PX4 EKF2's synthetic-sideslip fusion, measured here instead of assumed),
// so a poor guess of k only changes how fast it gets there. Vertical wind is not observable
// from y_b (horizontal in level flight) and is taken as zero.
//
// An airspeed sensor along x_b (pitot) adds h = x_b . (v - w), linear in w; it is dropped for
// the rest of the flight when it reads non-finite values, fails its innovation gate for
// pitot_fail_s in a row, or its low-passed normalised innovation squared (1 for a consistent
// sensor) exceeds pitot_max_mean_nis, or its reading stays within pitot_stuck_range_mps over
// pitot_stuck_window_s while the airspeed it should see moves by more than
// pitot_stuck_excitation_mps (stuck: water or a blocked line).
//
// The lateral force is averaged over decimation_samples IMU samples (the state estimate's
// specific force is low-passed, consecutive samples are not independent) and fused once per
// window. Flight-path safe: fixed-size Eigen types, no heap, no exceptions; a non-finite input
// is skipped, a non-finite or out-of-bound estimate resets the filter to its prior.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace apflight::wind_estimator {

struct WindEstimatorParams {
  int decimation_samples = 20;             // IMU samples per fusion (400 Hz / 20 = 20 Hz)
  double imu_period_s = 0.0025;            // IMU sample period
  double lateral_force_noise_mps2 = 0.4;   // 1-sigma of the window-mean f_y about the model
  double wind_random_walk_mps_rts = 0.05;  // wind process noise [m/s/sqrt(s)]
  double initial_wind_std_mps = 5.0;
  double initial_gain_per_m = 0.02;  // k guess; the fixed point does not depend on it
  double gain_log_std = 1.0;         // 1-sigma of ln k, initial and at most
  double gain_log_random_walk_rts = 0.02;
  double lateral_bias_std_mps2 = 0.1;  // prior 1-sigma of b_y (IMU turn-on bias class)
  double lateral_bias_random_walk_mps2_rts = 0.001;
  double min_airspeed_mps = 7.0;       // fuse only in wing-borne flight (ground or air speed above)
  double valid_std_mps = 0.7;          // valid when both horizontal 1-sigmas are below this
  double max_wind_mps = 20.0;          // a larger estimate is not believed: reset
  double innovation_gate_sigma = 5.0;  // a sample beyond this many sigma is rejected
  // Pitot (x_b airspeed) fusion.
  double airspeed_noise_mps = 0.5;
  double pitot_fail_s = 2.0;  // rejected this long in a row: the pitot is dropped
  double pitot_nis_time_constant_s = 3.0;
  double pitot_max_mean_nis = 9.0;
  double pitot_stuck_window_s = 3.0;
  double pitot_stuck_range_mps = 0.05;
  double pitot_stuck_excitation_mps = 0.3;
  // Share of the estimate given to the air-relative models: ramps to 1 over use_ramp_s once
  // the estimate is in use (its best-observed horizontal direction converged up to the gain k: a
  // straight flight observes the wind along the span, which is what coordination needs, while
  // the along-track component stays at its prior, zero, until a turn observes it), and is faded
  // with the ground speed between zero_speed_mps (hover: the low-speed models of the controllers
  // carry the wind there) and full_speed_mps.
  double use_ramp_s = 0.5;
  double zero_speed_mps = 3.0;
  double full_speed_mps = 6.0;
};

bool valid(const WindEstimatorParams& p);

using StateVec = Eigen::Vector4d;  // (w_N, w_E, ln k, b_y)

// The measurement model f_y = -k V_a v_a,y + b_y at state x and its Jacobian.
struct LateralForceModel {
  double force_mps2 = 0.0;
  Eigen::RowVector4d jacobian = Eigen::RowVector4d::Zero();  // d f_y / d x
  double airspeed_mps = 0.0;                                 // V_a
};
LateralForceModel lateral_force_model(const Eigen::Quaterniond& attitude,
                                      const Eigen::Vector3d& velocity_ned_mps,
                                      const StateVec& state);

// One IMU-rate sample of the navigation state.
struct WindInput {
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_b_mps2 = Eigen::Vector3d::Zero();  // bias-corrected, low-passed
  bool state_valid = false;                                         // attitude and velocity usable
};

struct WindEstimate {
  Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();      // D always 0 (not estimated)
  Eigen::Matrix2d covariance_m2ps2 = Eigen::Matrix2d::Zero();  // of (N, E)
  double side_force_gain_per_m = 0.0;                          // k
  double lateral_bias_mps2 = 0.0;                              // b_y
  bool valid = false;  // both horizontal 1-sigmas below valid_std_mps
  // The smaller horizontal 1-sigma given the side-force gain below valid_std_mps: the models
  // use the estimate.
  bool in_use = false;
  // Share of the estimate in use (see WindEstimatorParams::use_ramp_s), [0, 1].
  double use_weight = 0.0;
  double airspeed_mps = 0.0;             // |v - w| with the estimate (ground speed if not valid)
  double lateral_innovation_mps2 = 0.0;  // last f_y innovation
  double lateral_test_ratio = 0.0;       // innovation^2 / (gate^2 S); > 1 rejected
  double airspeed_innovation_mps = 0.0;  // last pitot innovation
  double airspeed_test_ratio = 0.0;
  bool pitot_in_use = false;
  bool pitot_failed = false;
  uint32_t fused = 0, rejected = 0, resets = 0;
};

class WindEstimator {
 public:
  // Invalid parameters: the estimate stays at its prior and is never valid.
  explicit WindEstimator(const WindEstimatorParams& params = {});
  bool params_valid() const { return params_ok_; }

  // Call at the IMU rate; fuses once every decimation_samples. Returns true when it fused.
  bool add_imu_sample(const WindInput& in);

  // A pitot reading: airspeed along x_b [m/s]; fused with the next window. NaN marks the sensor
  // as failed.
  void add_airspeed_sample(double airspeed_x_mps);

  const WindEstimate& estimate() const { return est_; }

  // The wind the air-relative models use at ground speed ground_speed_mps:
  // use_weight x speed fade x estimate (zero while not valid).
  Eigen::Vector3d model_wind_ned_mps(double ground_speed_mps) const;

  void reset();

 private:
  using Vec3 = Eigen::Vector3d;
  using Mat4 = Eigen::Matrix4d;
  void predict(double dt_s);
  void fuse_lateral_force(const WindInput& in, double mean_fy_mps2);
  void fuse_airspeed(const WindInput& in);
  // Scalar measurement update with Jacobian H; returns false if gated out.
  bool scalar_update(double innovation, const Eigen::RowVector4d& H, double noise_var,
                     double* test_ratio);
  void check_and_publish(const WindInput& in);
  void drop_pitot();
  // Stuck-reading test over consecutive windows; true when this window shows a stuck pitot.
  bool pitot_stuck(double reading_mps, double predicted_mps, double dt_s);
  Vec3 air_velocity_ned(const WindInput& in) const;
  bool wing_borne(const WindInput& in, double estimated_airspeed_mps) const;

  WindEstimatorParams p_;
  bool params_ok_ = false;
  StateVec x_ = StateVec::Zero();
  Mat4 P_ = Mat4::Zero();
  int window_count_ = 0;
  double window_fy_sum_ = 0.0;
  bool have_airspeed_ = false;
  double airspeed_x_mps_ = 0.0;
  double pitot_rejected_s_ = 0.0;
  double pitot_nis_ = 0.0;  // low-passed normalised innovation squared
  struct StuckWindow {
    double elapsed_s = 0.0;
    double reading_min = 0.0, reading_max = 0.0, predicted_min = 0.0, predicted_max = 0.0;
  };
  StuckWindow stuck_window_;
  WindEstimate est_;
};

}  // namespace apflight::wind_estimator
