// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Online estimate of the MPC's aerodynamic parameter c_z (paper Sec. IV-C, eq. cz-estimation):
//   c_z = a_p,Bz / V^2,
// the body-z component of the proper acceleration (the accelerometer's specific force: thrust
// acts along x_b only, so it drops out) divided by the squared airspeed. As in the paper, the
// accelerometer reading is low-pass filtered (2nd-order Butterworth) and the division uses a
// denominator offset and clamping:
//   c_z = clamp( lpf(f_Bz) / (V^2 + v0^2), cz_min, cz_max ).
// The offset biases the estimate by the factor V^2 / (V^2 + v0^2) (1 % at 10 m/s with v0 = 1),
// but the force the MPC predicts from it, c_z V^2, is then off by at most |c_z| v0^2, and
// accelerometer noise at low speed reaches that force at most 1:1 for any v0.
//
// Flight-path safe: no heap, no exceptions; NaN / inf / negative-airspeed inputs are rejected
// (the last good value is held and flagged), bad parameters give a constant safe estimate.
#include "aero_estimator/butterworth_lowpass.hpp"

namespace apflight::aero_estimator {

struct CzEstimatorParams {
  double sample_rate_hz = 400.0;  // IMU rate the estimator is called at
  double cutoff_hz = 10.0;        // low-pass on the accelerometer z reading
  double speed_offset_mps = 1.0;  // v0 in V^2 + v0^2
  // Clamp range [1/m]. The airframe tables (shared/aero README, beta = 0) divided by the 2 kg
  // mass span -0.144 (flat plate, alpha = 90 deg) .. +0.073 (alpha = -30 deg); the bounds add
  // ~40 % margin, which covers hover (alpha ~ 90 deg) to 14 m/s level flight.
  double cz_min_per_m = -0.2;
  double cz_max_per_m = 0.1;
  double cz_initial_per_m = 0.0;  // returned before the first valid sample
};

bool valid(const CzEstimatorParams& p);

struct CzEstimate {
  double cz_per_m = 0.0;
  bool clamped = false;         // the raw ratio was outside [cz_min, cz_max]
  bool input_rejected = false;  // this sample was not finite (or airspeed < 0): value held
  bool params_invalid = false;  // the estimator was configured with invalid parameters
};

class CzEstimator {
 public:
  explicit CzEstimator(const CzEstimatorParams& params = {});

  bool params_valid() const { return params_ok_; }

  // specific_force_bz_mps2: accelerometer z in body frame B (specific force = a_p, m/s^2);
  // airspeed_mps: |v_air| (the ground speed |v| under the framework's wind-free assumption).
  CzEstimate update(double specific_force_bz_mps2, double airspeed_mps);

  // Last good estimate.
  double cz_per_m() const { return cz_; }
  // Filtered accelerometer z of the last good sample.
  double filtered_force_bz_mps2() const { return filtered_; }

  void reset();

 private:
  CzEstimatorParams params_;
  bool params_ok_ = false;
  ButterworthLowpass2 lpf_;
  bool started_ = false;
  double cz_ = 0.0;
  double filtered_ = 0.0;
};

}  // namespace apflight::aero_estimator
