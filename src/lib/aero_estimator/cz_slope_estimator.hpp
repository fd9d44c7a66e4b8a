// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Online estimate of the local slope dc_z/dalpha of the normal-force coefficient, the gain
// kappa of the MPC's c_z model dc_z/dt = kappa alpha_dot (not in the paper, which fixes kappa).
//
// Why: one constant kappa cannot suit every airframe. The c_z(alpha) curves of the three SITL
// airframes have slopes from about -0.17 1/(m rad) (before stall) to nearly 0 (the post-stall
// plateaus of lyu_global and ma_bspline at 15-45 deg), and an MPC whose kappa is far from the
// slope where it flies swings alpha for normal force it does not get, or withholds alpha it
// needs. The slope is learnt in flight from the same measurement as c_z itself, so the
// controller still needs no prior model of the airframe.
//
// Method: the c_z estimates are binned by angle of attack (bins of bin_width_rad over
// [alpha_min_rad, alpha_max_rad]; each bin an exponentially weighted mean of alpha and c_z with a
// memory of bin_memory_samples, so it follows a slowly changing airframe). The slope at a query
// alpha is the weighted least-squares line through the bins within +-half_width_rad that hold
// at least min_bin_samples. A sliding time window would not do: after a transition (alpha
// sweeping 90 -> 15 deg) its variance is the sweep's for many seconds, and the slope the secant
// of the whole curve instead of the local one. The transitions fill the table, level flight
// refines it where the vehicle flies. alpha passes the c_z estimator's low-pass so that both
// lag alike (unbiased bins while alpha sweeps). Samples below min_speed_mps (c_z is then the
// ratio of two small numbers) are skipped.
//
// Flight-path safe: fixed-size storage, no heap, no exceptions; non-finite inputs are skipped;
// with invalid parameters the estimator never reports a slope.
#include <array>

#include "aero_estimator/butterworth_lowpass.hpp"

namespace apflight::aero_estimator {

struct CzSlopeEstimatorParams {
  double sample_rate_hz = 400.0;      // update() call rate
  double cutoff_hz = 10.0;            // the c_z estimator's low-pass (applied to alpha here)
  double min_speed_mps = 6.0;         // skip slower samples
  double alpha_min_rad = -0.5236;     // -30 deg: table range (samples outside are skipped)
  double alpha_max_rad = 2.0944;      // 120 deg
  double bin_width_rad = 0.043633;    // 2.5 deg
  double bin_memory_samples = 400.0;  // EW memory of a bin (1 s of samples in it at 400 Hz)
  double min_bin_samples = 40.0;      // a bin takes part in the slope once it holds this many
  double half_width_rad = 0.174533;   // 10 deg: the slope's neighbourhood
  int min_bins = 3;                   // bins needed in the neighbourhood
};

bool valid(const CzSlopeEstimatorParams& p);

struct CzSlopeEstimate {
  double slope_per_m_rad = 0.0;  // meaningful only if valid
  bool valid = false;            // enough learnt bins around the query alpha
  int bins_used = 0;
};

class CzSlopeEstimator {
 public:
  static constexpr int kMaxBins = 96;

  explicit CzSlopeEstimator(const CzSlopeEstimatorParams& params = {});

  bool params_valid() const { return params_ok_; }

  // alpha_rad: angle of attack (raw: filtered here); cz_per_m: the (filtered) c_z estimate;
  // speed_mps: |v|. Returns the filtered alpha the sample was binned at (NaN if skipped).
  double update(double alpha_rad, double cz_per_m, double speed_mps);

  // Local slope of the learnt curve at alpha_rad.
  CzSlopeEstimate slope(double alpha_rad) const;

  // The table's grid, for publishing the slope at every bin centre (the MPC evaluates the curve
  // along its horizon, not only at the current alpha).
  int num_bins() const { return num_bins_; }
  double alpha_min_rad() const { return params_.alpha_min_rad; }
  double bin_width_rad() const { return params_.bin_width_rad; }
  double bin_centre_rad(int i) const {
    return params_.alpha_min_rad + (i + 0.5) * params_.bin_width_rad;
  }

  // The learnt curve at alpha_rad: linear between the means of the two learnt bins whose mean
  // alphas are nearest below and above it, no further apart than two bin widths; false if there
  // are none.
  bool curve_value(double alpha_rad, double* cz_per_m) const;

  // c_z at the present alpha from a c_z that passed the c_z estimator's low-pass: alpha passes
  // the same filter here (update() returns it), so the filter's lag is known and the learnt
  // curve C carries c_z over it: cz + C(alpha_now) - C(alpha_filtered); cz itself where C is not
  // learnt at both.
  double carry_over_lag(double cz_filtered_per_m, double alpha_filtered_rad,
                        double alpha_now_rad) const;

  // Learnt mean c_z of the bin holding alpha_rad; false if the bin holds < min_bin_samples.
  bool bin_value(double alpha_rad, double* cz_per_m) const;

  void reset();

 private:
  struct Bin {
    double samples = 0.0;  // min(count, memory)
    double mean_alpha_rad = 0.0;
    double mean_cz_per_m = 0.0;
  };
  int bin_index(double alpha_rad) const;  // -1 outside the table

  CzSlopeEstimatorParams params_;
  bool params_ok_ = false;
  int num_bins_ = 0;
  ButterworthLowpass2 alpha_lpf_;
  bool filter_started_ = false;
  std::array<Bin, kMaxBins> bins_{};
};

// The MPC's kappa from the learnt slope: scale x slope, clamped. Measured in SITL with constant
// kappas (docs/control_design.md): well below the slope in magnitude the MPC asks for more alpha
// than the airframe needs (phi_theory, slope ~ -0.10 at 25-30 deg: kappa -0.05 swung alpha +-12
// deg; lyu_global at 14 m/s, slope ~ -0.15: -0.05 swung it +-12 deg), well above it the MPC
// withholds alpha (ma_bspline on its plateau at 12 m/s: -0.17 swung +-9 deg). On a plateau the
// slope is ~0 and alpha would no longer change the modelled force (kappa 0 flew 41 deg sideslip),
// hence the least-negative bound. While no slope is learnt around alpha (hover, the first
// transition) the fallback applies.
struct KappaSchedule {
  double fallback_per_m_rad = -0.1;
  double scale = 1.0;
  double most_negative_per_m_rad = -0.3;
  double least_negative_per_m_rad = -0.03;
};

bool valid(const KappaSchedule& s);

// Always finite for a valid schedule; the fallback for an invalid estimate.
double mpc_kappa(const CzSlopeEstimate& e, const KappaSchedule& s);

}  // namespace apflight::aero_estimator
