// SPDX-License-Identifier: BSD-3-Clause
#include "aero_estimator/cz_slope_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "aero_estimator/angle_of_attack.hpp"
#include "aero_estimator/butterworth_lowpass.hpp"

namespace apflight::aero_estimator {
namespace {

constexpr double kFs = 400.0;
constexpr double kDeg = M_PI / 180.0;
using Curve = std::function<double(double)>;

// Feeds alpha(t) through a c_z curve for `seconds`; c_z passes the c_z estimator's 10 Hz
// low-pass as in the estimator module (alpha is given raw, the estimator filters it itself).
void fly(CzSlopeEstimator* e, const Curve& cz_of_alpha, const std::function<double(double)>& alpha,
         double seconds, double speed = 12.0, double noise = 0.0, bool filter_cz = true) {
  ButterworthLowpass2 cz_lpf;
  cz_lpf.configure(kFs, 10.0);
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  const int count = static_cast<int>(seconds * kFs);
  for (int i = 0; i < count; ++i) {
    const double a = alpha(i / kFs);
    const double cz = cz_of_alpha(a) + noise * n(rng);
    if (i == 0) cz_lpf.reset(cz);
    const double cz_filtered = cz_lpf.apply(cz);
    e->update(a, filter_cz ? cz_filtered : cz, speed);
  }
}

// A forward transition: alpha from 90 down to 10 deg at 15 deg/s (the SITL transitions' pace).
std::function<double(double)> sweep(double from_deg, double to_deg, double rate_deg_s) {
  return [=](double t) {
    const double d = std::min(std::abs(to_deg - from_deg), rate_deg_s * t);
    return (from_deg + (to_deg > from_deg ? d : -d)) * kDeg;
  };
}
std::function<double(double)> sine(double centre_deg, double amp_deg, double freq_hz) {
  return
      [=](double t) { return (centre_deg + amp_deg * std::sin(2.0 * M_PI * freq_hz * t)) * kDeg; };
}

// Steep below 15 deg, a plateau above: lyu_global / ma_bspline-like.
double stall_curve(double a) {
  return a < 15.0 * kDeg ? -0.17 * a : -0.17 * 15.0 * kDeg - 0.01 * (a - 15.0 * kDeg);
}

TEST(CzSlopeEstimator, RecoversTheSlopeOfALinearCurveAfterASweep) {
  for (const double k : {-0.17, -0.1, -0.03, 0.05}) {
    CzSlopeEstimator e;
    fly(
        &e, [k](double a) { return -0.07 + k * (a - 0.3); }, sweep(90, 10, 15), 6.0);
    for (const double q : {15.0, 40.0, 80.0}) {
      const CzSlopeEstimate s = e.slope(q * kDeg);
      ASSERT_TRUE(s.valid) << k << " at " << q;
      EXPECT_GE(s.bins_used, 3);
      EXPECT_NEAR(s.slope_per_m_rad, k, 0.01 * std::abs(k)) << k << " at " << q;
    }
    // never visited: no slope
    EXPECT_FALSE(e.slope(-20.0 * kDeg).valid);
    EXPECT_FALSE(e.slope(110.0 * kDeg).valid);
  }
}

// The local slope, not the secant of the sweep (what a sliding time window would give).
TEST(CzSlopeEstimator, GivesTheLocalSlopeOfAStallCurve) {
  CzSlopeEstimator e;
  fly(&e, stall_curve, sweep(90, -5, 15), 7.0);
  EXPECT_NEAR(e.slope(3.0 * kDeg).slope_per_m_rad, -0.17, 0.005);
  EXPECT_NEAR(e.slope(30.0 * kDeg).slope_per_m_rad, -0.01, 0.003);
  EXPECT_NEAR(e.slope(70.0 * kDeg).slope_per_m_rad, -0.01, 0.003);
  const double at_kink = e.slope(15.0 * kDeg).slope_per_m_rad;
  EXPECT_LT(at_kink, -0.03);
  EXPECT_GT(at_kink, -0.15);
}

// Level flight alone (alpha +-4 deg about 14 deg) learns the slope where it flies.
TEST(CzSlopeEstimator, LearnsFromLevelFlightExcitation) {
  CzSlopeEstimator e;
  fly(
      &e, [](double a) { return -0.062 * a; }, sine(14.0, 4.0, 0.2), 20.0, 14.0, 0.003);
  const CzSlopeEstimate s = e.slope(14.0 * kDeg);
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.slope_per_m_rad, -0.062, 0.008);
  EXPECT_FALSE(e.slope(40.0 * kDeg).valid);
}

// While alpha sweeps, the c_z low-pass delays c_z by ~22 ms; without the same filter on alpha
// each bin would hold c_z of a different alpha, and a sweep down and a sweep up would disagree
// (by 0.0027 1/m at 20 deg/s on a -0.17 slope).
TEST(CzSlopeEstimator, BinsAreUnbiasedWhileAlphaSweeps) {
  const auto curve = [](double a) { return -0.17 * a; };
  const auto bin_after = [&](const std::function<double(double)>& alpha, bool filter_cz) {
    CzSlopeEstimator e;
    fly(&e, curve, alpha, 4.5, 12.0, 0.0, filter_cz);
    double cz = std::nan("");
    EXPECT_TRUE(e.bin_value(50.0 * kDeg, &cz));
    return cz;
  };
  const double down = bin_after(sweep(90, 10, 20), true), up = bin_after(sweep(10, 90, 20), true);
  EXPECT_NEAR(down, up, 2e-4);
  EXPECT_NEAR(down, curve(51.25 * kDeg), 0.17 * 1.25 * kDeg);  // within the bin [50, 52.5)
  // the test can tell: with the lags mismatched (c_z unfiltered) the two sweeps disagree
  EXPECT_GT(std::abs(bin_after(sweep(90, 10, 20), false) - bin_after(sweep(10, 90, 20), false)),
            0.002);
}

TEST(CzSlopeEstimator, ForgetsAnOldCurve) {
  CzSlopeEstimator e;
  fly(
      &e, [](double a) { return -0.1 * a; }, sine(30.0, 4.0, 0.5), 20.0);
  EXPECT_NEAR(e.slope(30.0 * kDeg).slope_per_m_rad, -0.1, 0.002);
  // the airframe changes (icing, damage): the bins follow within their memory
  fly(
      &e, [](double a) { return -0.03 * a; }, sine(30.0, 4.0, 0.5), 20.0);
  EXPECT_NEAR(e.slope(30.0 * kDeg).slope_per_m_rad, -0.03, 0.002);
}

TEST(CzSlopeEstimator, SkipsSlowAndInvalidSamples) {
  CzSlopeEstimator e;
  fly(
      &e, [](double a) { return -0.1 * a; }, sweep(90, 10, 15), 6.0);
  const double learnt = e.slope(40.0 * kDeg).slope_per_m_rad;
  // hover-speed garbage (the opposite slope) is not learnt
  fly(
      &e, [](double a) { return 0.3 * a; }, sweep(90, 10, 15), 6.0, 3.0);
  EXPECT_NEAR(e.slope(40.0 * kDeg).slope_per_m_rad, learnt, 1e-15);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(e.update(kNan, -0.05, 12.0)));
  EXPECT_TRUE(std::isnan(e.update(0.7, kInf, 12.0)));
  EXPECT_TRUE(std::isnan(e.update(0.7, -0.05, kNan)));
  for (int i = 0; i < 2000; ++i) e.update(3.0, 1.0, 12.0);  // reversed flow: outside the table
  EXPECT_NEAR(e.slope(40.0 * kDeg).slope_per_m_rad, learnt, 1e-15);
  EXPECT_FALSE(e.slope(kNan).valid);
  e.reset();
  EXPECT_FALSE(e.slope(40.0 * kDeg).valid);
}

// The learnt curve between bin means: on a stall curve it follows both sides of the break.
TEST(CzSlopeEstimator, CurveValueInterpolatesTheLearntBins) {
  CzSlopeEstimator e;
  fly(&e, stall_curve, sweep(90, -5, 15), 7.0);
  for (const double a : {0.0, 5.0, 14.0, 15.0, 16.0, 30.0, 70.0}) {
    double cz = 0.0;
    ASSERT_TRUE(e.curve_value(a * kDeg, &cz)) << a;
    // Within the sag of the chord between two bin means across the break (0.16 x 1.25 deg / 2).
    EXPECT_NEAR(cz, stall_curve(a * kDeg), 0.002) << a;
  }
  double cz = 0.0;
  EXPECT_FALSE(e.curve_value(-20.0 * kDeg, &cz));  // never flown
  EXPECT_FALSE(e.curve_value(std::nan(""), &cz));
  EXPECT_FALSE(CzSlopeEstimator().curve_value(10.0 * kDeg, &cz));  // nothing learnt
}

// At the pace of a pitch oscillation at 16 m/s (alpha 0..20 deg at 1.7 Hz) the 10 Hz low-pass
// puts c_z 0.0075 1/m (1.9 m/s^2 of normal force) behind alpha across the stall break; carried over
// the lag along the learnt curve it is within a third of that. Where nothing is learnt c_z stays.
TEST(CzSlopeEstimator, CarriesTheFilteredCzOverTheFilterLag) {
  CzSlopeEstimator e;
  fly(&e, stall_curve, sweep(90, -5, 15), 7.0);
  ButterworthLowpass2 cz_lpf;
  cz_lpf.configure(kFs, 10.0);
  const auto alpha = sine(10.0, 10.0, 1.7);
  double lag_err = 0.0, carried_err = 0.0;
  for (int i = 0; i < static_cast<int>(3.0 * kFs); ++i) {
    const double a = alpha(i / kFs);
    if (i == 0) cz_lpf.reset(stall_curve(a));
    const double cz_filtered = cz_lpf.apply(stall_curve(a));
    const double a_filtered = e.update(a, cz_filtered, 16.0);
    if (i < static_cast<int>(kFs)) continue;  // filters settled
    lag_err = std::max(lag_err, std::abs(cz_filtered - stall_curve(a)));
    carried_err = std::max(carried_err,
                           std::abs(e.carry_over_lag(cz_filtered, a_filtered, a) - stall_curve(a)));
  }
  EXPECT_GT(lag_err, 0.006);
  EXPECT_LT(carried_err, lag_err / 3.0);
  EXPECT_EQ(e.carry_over_lag(-0.05, 110.0 * kDeg, 115.0 * kDeg), -0.05);
  EXPECT_EQ(e.carry_over_lag(-0.05, std::nan(""), 10.0 * kDeg), -0.05);
}

TEST(CzSlopeEstimator, RejectsBadParameters) {
  const auto bad = [](auto mutate) {
    CzSlopeEstimatorParams p;
    mutate(&p);
    return !valid(p);
  };
  EXPECT_TRUE(valid(CzSlopeEstimatorParams{}));
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->bin_width_rad = 0.0; }));
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->bin_width_rad = 1e-3; }));  // > kMaxBins
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->half_width_rad = std::nan(""); }));
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->cutoff_hz = 300.0; }));
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->min_bin_samples = 1000.0; }));
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->min_speed_mps = -1.0; }));
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->min_bins = 1; }));
  EXPECT_TRUE(bad([](CzSlopeEstimatorParams* p) { p->alpha_max_rad = p->alpha_min_rad; }));
  CzSlopeEstimatorParams p;
  p.bin_width_rad = -1.0;
  CzSlopeEstimator e(p);
  EXPECT_FALSE(e.params_valid());
  fly(
      &e, [](double a) { return -0.1 * a; }, sweep(90, 10, 15), 6.0);
  EXPECT_FALSE(e.slope(40.0 * kDeg).valid);
}

TEST(KappaSchedule, ScalesClampsAndFallsBack) {
  KappaSchedule k;  // [-0.3, -0.03], fallback -0.1
  ASSERT_TRUE(valid(k));
  CzSlopeEstimate e;
  e.valid = true;
  e.slope_per_m_rad = -0.062;
  EXPECT_NEAR(mpc_kappa(e, k), -0.062, 1e-15);  // scale 1: the slope itself
  k.scale = 1.3;
  EXPECT_NEAR(mpc_kappa(e, k), -0.0806, 1e-12);
  e.slope_per_m_rad = 0.01;  // a plateau's noise: never a positive or zero kappa
  EXPECT_EQ(mpc_kappa(e, k), -0.03);
  e.slope_per_m_rad = -1.0;
  EXPECT_EQ(mpc_kappa(e, k), -0.3);
  e.slope_per_m_rad = std::nan("");
  EXPECT_EQ(mpc_kappa(e, k), -0.1);
  e.slope_per_m_rad = -0.062;
  e.valid = false;
  EXPECT_EQ(mpc_kappa(e, k), -0.1);
  KappaSchedule bad = k;
  bad.most_negative_per_m_rad = 0.0;
  EXPECT_FALSE(valid(bad));
  bad = k;
  bad.scale = 0.0;
  EXPECT_FALSE(valid(bad));
}

TEST(AngleOfAttack, OfTheBodyVelocity) {
  // thrust axis x_b pitched up by 60 deg from the horizontal (north), flying north at 10 m/s:
  // v_B = (10 cos 60, 0, 10 sin 60) -> alpha = 60 deg
  const Eigen::Quaterniond q(Eigen::AngleAxisd(60.0 * kDeg, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(angle_of_attack_rad(q, Eigen::Vector3d(10.0, 0.0, 0.0), 0.0), 60.0 * kDeg, 1e-12);
  EXPECT_EQ(angle_of_attack_rad(q, Eigen::Vector3d::Zero(), 1.5), 1.5);
  EXPECT_EQ(angle_of_attack_rad(q, Eigen::Vector3d(0.5, 0.0, 0.0), 1.5, 1.0), 1.5);
}

}  // namespace
}  // namespace apflight::aero_estimator
