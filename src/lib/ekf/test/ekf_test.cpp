// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop tests of the EKF against the deterministic truth generator (truth_sim.hpp):
// tracking accuracy, GNSS outage, outlier rejection, NEES consistency, covariance health,
// NaN robustness and latency compensation.
#include "ekf/ekf.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "constants/constants.hpp"
#include "truth_sim.hpp"

namespace apflight::ekf {
namespace {

using Eigen::Vector3d;
using test::Scenario;
using test::SimConfig;
using test::TruthPoint;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

struct ErrorStats {
  double pos_sq = 0.0, vel_sq = 0.0, att_sq = 0.0;
  int n = 0;
  double max_pos = 0.0;
  void add(const EkfOutput& out, const TruthPoint& truth) {
    const double ep = (out.pos_ned_m - truth.pos_ned_m).norm();
    pos_sq += ep * ep;
    vel_sq += (out.vel_ned_mps - truth.vel_ned_mps).squaredNorm();
    const double ea = test::attitudeErrorRad(out.att, truth.att);
    att_sq += ea * ea;
    max_pos = std::max(max_pos, ep);
    ++n;
  }
  double posRms() const { return std::sqrt(pos_sq / n); }
  double velRms() const { return std::sqrt(vel_sq / n); }
  double attRmsDeg() const { return std::sqrt(att_sq / n) * kRadToDeg; }
};

// Runs a scenario; `each` is called after every IMU step with the filter and scenario.
void run(const SimConfig& sim, Ekf& ekf,
         const std::function<void(const Ekf&, const Scenario&)>& each) {
  Scenario scenario(sim);
  while (scenario.step(ekf)) each(ekf, scenario);
}

TEST(Ekf, InitialisesFromAccelAndMagAtRestInTailSitterHover) {
  SimConfig sim;
  sim.duration_s = 2.5;
  sim.accel_bias_init_std_mps2 = 0.0;  // not separable from tilt at rest
  Ekf ekf(test::matchedEkfConfig(sim));
  Vector3d force_sum = Vector3d::Zero();
  int force_n = 0;
  EXPECT_EQ(ekf.config_error(), nullptr);
  double init_time = -1.0;
  double att_err_at_1s = -1.0;
  run(sim, ekf, [&](const Ekf& f, const Scenario& s) {
    if (init_time < 0.0 && f.status().initialized) init_time = s.timeS();
    if (std::abs(s.timeS() - 1.0) < 1e-9) {
      att_err_at_1s = test::attitudeErrorRad(f.output().att, s.truthNow().att) * kRadToDeg;
    }
    if (s.timeS() >= 1.5) {
      force_sum += f.output().specific_force_body_mps2;
      ++force_n;
    }
  });
  // 80 samples at 400 Hz are averaged.
  EXPECT_NEAR(init_time, 0.2, 0.003);
  EXPECT_TRUE(ekf.status().attitude_valid);
  EXPECT_GE(att_err_at_1s, 0.0);
  EXPECT_LT(att_err_at_1s, 2.0);
  // At rest with the thrust axis up the filtered specific force is +g along body x.
  // (averaged over 1 s: the 30 Hz low-pass leaves ~0.3 m/s^2 of vibration noise per sample).
  const Vector3d force_mean = force_sum / force_n;
  EXPECT_NEAR(force_mean.x(), kGravity_mps2, 0.05);
  EXPECT_LT(force_mean.tail<2>().norm(), 0.05);
}

TEST(Ekf, DoesNotInitialiseWhileMoving) {
  Ekf ekf;
  MagSample mag;
  mag.field_body = Vector3d(0.2, 0.0, 0.45);
  ekf.push_mag(mag);
  ImuSample imu;
  for (int i = 1; i <= 400; ++i) {
    imu.time_us = static_cast<std::uint64_t>(i) * 2500;
    imu.gyro_radps = Vector3d(0.0, 0.0, (i % 2 == 0) ? 1.0 : 0.0);  // not at rest
    imu.accel_mps2 = Vector3d(kGravity_mps2, 0.0, 0.0);
    ekf.update(imu);
  }
  EXPECT_FALSE(ekf.status().initialized);
  mag.time_us = imu.time_us;
  ekf.push_mag(mag);
  for (int i = 401; i <= 480; ++i) {
    imu.time_us = static_cast<std::uint64_t>(i) * 2500;
    imu.gyro_radps.setZero();
    ekf.update(imu);
  }
  EXPECT_TRUE(ekf.status().initialized);
}

TEST(Ekf, TracksTheTwelveMeterPerSecondCircleWithRtkGnss) {
  SimConfig sim;
  sim.seed = 1;
  Ekf ekf(test::matchedEkfConfig(sim));
  ErrorStats cruise;
  ErrorStats cruise_horizon;  // filter state at the fusion horizon, vs truth at that time
  ErrorStats whole;
  bool flags_ok = true;
  double rate_err_sq = 0.0;
  int rate_n = 0;
  run(sim, ekf, [&](const Ekf& f, const Scenario& s) {
    const double t = s.timeS();
    if (t >= 5.0) {
      whole.add(f.output(), s.truthNow());
      const auto& st = f.status();
      flags_ok = flags_ok && st.attitude_valid && st.velocity_valid && st.position_valid &&
                 !st.dead_reckoning;
    }
    if (t >= 15.0 && t <= 55.0) {
      cruise.add(f.output(), s.truthNow());
      EkfOutput h;
      h.pos_ned_m = f.horizon_state().pos_ned_m;
      h.vel_ned_mps = f.horizon_state().vel_ned_mps;
      h.att = f.horizon_state().att;
      cruise_horizon.add(h, s.truthAt(static_cast<double>(f.status().horizon_time_us) * 1e-6));
      const Vector3d rate_truth = s.trajectory().meanRate(t - 0.0025, t);
      rate_err_sq += (f.output().rate_body_radps - rate_truth).squaredNorm();
      ++rate_n;
    }
  });
  std::printf(
      "[circle 12 m/s, RTK] cruise RMS (3-D error norm): pos %.4f m, vel %.4f m/s, "
      "att %.3f deg; at the fusion horizon: pos %.4f m, vel %.4f m/s, att %.3f deg; "
      "whole flight max pos err %.3f m\n",
      cruise.posRms(), cruise.velRms(), cruise.attRmsDeg(), cruise_horizon.posRms(),
      cruise_horizon.velRms(), cruise_horizon.attRmsDeg(), whole.max_pos);
  EXPECT_LE(cruise.posRms(), 0.05);
  EXPECT_LE(cruise.velRms(), 0.05);
  EXPECT_LE(cruise.attRmsDeg(), 1.0);
  EXPECT_LE(whole.max_pos, 0.2);  // incl. transitions and hover
  EXPECT_TRUE(flags_ok);
  // Bias-corrected rate: only the white noise (0.003/sqrt(2.5 ms) = 0.06 rad/s/axis) remains.
  EXPECT_LT(std::sqrt(rate_err_sq / rate_n), 0.06 * std::sqrt(3.0) * 1.1);
  const auto& st = ekf.status();
  EXPECT_GT(st.gnss_pos.accepted, 600u);
  EXPECT_GT(st.baro.accepted, 3000u);
  EXPECT_GT(st.mag.accepted, 3000u);
  EXPECT_EQ(st.gnss_pos.stale, 0u);
  EXPECT_EQ(st.buffer_overflows, 0u);
  EXPECT_EQ(st.gnss_resets, 2u);  // position + velocity reset to the first fix only
}

TEST(Ekf, DeadReckonsThroughAFiveSecondGnssOutageAndRecovers) {
  SimConfig sim;
  sim.seed = 2;
  sim.duration_s = 45.0;
  sim.gnss_outage_start_s = 30.0;
  sim.gnss_outage_end_s = 35.0;
  Ekf ekf(test::matchedEkfConfig(sim));
  double err_end_outage = -1.0, max_err_outage = 0.0, max_err_after = 0.0;
  bool dr_seen = false, valid_during = true, dr_cleared_by_37 = false, dr_after_37 = false;
  run(sim, ekf, [&](const Ekf& f, const Scenario& s) {
    const double t = s.timeS();
    const auto& st = f.status();
    const double err = (f.output().pos_ned_m - s.truthNow().pos_ned_m).norm();
    if (t >= 30.0 && t < 35.1) {  // first returning fix (35.0 s) is fused at 35.12 s
      max_err_outage = std::max(max_err_outage, err);
      err_end_outage = err;  // last value before the first returning fix is fused
      valid_during = valid_during && st.position_valid && st.velocity_valid && st.attitude_valid;
    }
    if (t >= 31.5 && t < 35.0) dr_seen = dr_seen || st.dead_reckoning;
    if (t >= 31.5 && t < 35.0 && !st.dead_reckoning) dr_seen = false;
    if (t >= 36.0 && t < 37.0 && !st.dead_reckoning) dr_cleared_by_37 = true;
    if (t >= 37.0) {
      dr_after_37 = dr_after_37 || st.dead_reckoning;
      max_err_after = std::max(max_err_after, err);
    }
  });
  std::printf(
      "[outage 5 s] error at end of outage %.3f m (max %.3f m), max after recovery %.4f m\n",
      err_end_outage, max_err_outage, max_err_after);
  EXPECT_TRUE(dr_seen);
  EXPECT_TRUE(valid_during);
  EXPECT_LE(err_end_outage, 2.0);
  EXPECT_LE(max_err_outage, 2.0);
  EXPECT_TRUE(dr_cleared_by_37);
  EXPECT_FALSE(dr_after_37);
  EXPECT_LE(max_err_after, 0.15);  // back within 3x the nominal RMS bound
}

TEST(Ekf, LongGnssOutageInvalidatesPositionAfterTheDeadReckoningLimitAndRecovers) {
  SimConfig sim;
  sim.seed = 6;
  sim.duration_s = 42.0;
  sim.gnss_outage_start_s = 18.0;
  sim.gnss_outage_end_s = 33.0;
  Ekf ekf(test::matchedEkfConfig(sim));
  bool dr_at_25 = false, pos_valid_at_25 = false, invalid_at_30 = true, att_valid = true;
  bool valid_again_by_35 = false;
  double max_err_after = 0.0;
  const std::uint32_t resets_before = 2;  // first fix: position + velocity
  std::uint32_t fake_fusions_at_29 = 0;
  Scenario scenario(sim);
  while (scenario.step(ekf)) {
    const double t = scenario.timeS();
    if (t < 1.0) continue;
    ekf.set_on_ground(t < 3.0);
    const auto& st = ekf.status();
    att_valid = att_valid && st.attitude_valid;
    if (std::abs(t - 25.0) < 1e-9) {
      dr_at_25 = st.dead_reckoning;
      pos_valid_at_25 = st.position_valid;
    }
    if (std::abs(t - 29.0) < 1e-9) fake_fusions_at_29 = st.fake_pos_fusions;
    if (t > 28.3 && t < 33.0) {  // 10 s after the last fix (17.9 s) + the 0.12 s horizon
      invalid_at_30 =
          invalid_at_30 && !st.position_valid && !st.velocity_valid && !st.dead_reckoning;
    }
    if (t >= 34.9 && t < 35.0) valid_again_by_35 = st.position_valid && !st.dead_reckoning;
    if (t >= 35.0) {
      max_err_after =
          std::max(max_err_after, (ekf.output().pos_ned_m - scenario.truthNow().pos_ned_m).norm());
    }
  }
  EXPECT_TRUE(dr_at_25);
  EXPECT_TRUE(pos_valid_at_25);
  EXPECT_TRUE(invalid_at_30);
  EXPECT_TRUE(att_valid);
  EXPECT_GT(fake_fusions_at_29, 0u);  // weak pseudo position once dead reckoning expired
  EXPECT_TRUE(valid_again_by_35);
  EXPECT_GE(ekf.status().gnss_resets, resets_before);
  EXPECT_LE(max_err_after, 0.15);
}

TEST(Ekf, RejectsASingleFiftyMetreGnssSpike) {
  SimConfig sim;
  sim.seed = 3;
  sim.duration_s = 40.0;
  SimConfig spiky = sim;
  spiky.gnss_spike_time_s = 30.0;
  Ekf base(test::matchedEkfConfig(sim));
  Ekf with_spike(test::matchedEkfConfig(spiky));
  Scenario s_base(sim), s_spike(spiky);
  double max_diff = 0.0;
  double max_ratio = 0.0;
  while (s_base.step(base) && s_spike.step(with_spike)) {
    max_diff = std::max(max_diff, (base.output().pos_ned_m - with_spike.output().pos_ned_m).norm());
    max_ratio = std::max(max_ratio, with_spike.status().gnss_pos.test_ratio);
  }
  std::printf(
      "[spike 50 m] max position difference to the spike-free run %.3g m, test ratio %.3g\n",
      max_diff, max_ratio);
  EXPECT_EQ(with_spike.status().gnss_pos.rejected, base.status().gnss_pos.rejected + 1);
  EXPECT_EQ(with_spike.status().gnss_resets, base.status().gnss_resets);
  EXPECT_GT(max_ratio, 100.0);
  EXPECT_LE(max_diff, 0.1);
}

// A barometer whose offset jumps (a pressure step, a knocked port) is rejected at first; after
// baro_reset_timeout_s its offset state is re-referenced and it is fused again, while the
// height estimate stays with GNSS throughout. Without the reset it would stay locked out.
TEST(Ekf, ReReferencesABarometerLockedOutByAnOffsetStep) {
  SimConfig sim;
  sim.seed = 4;
  sim.duration_s = 40.0;
  sim.baro_step_time_s = 20.0;
  sim.baro_step_m = 15.0;
  Ekf ekf(test::matchedEkfConfig(sim));
  Scenario scenario(sim);
  double max_height_error_m = 0.0;
  std::uint32_t accepted_at_step = 0;
  while (scenario.step(ekf)) {
    const double t = scenario.timeS();
    if (t < 20.0) accepted_at_step = ekf.status().baro.accepted;
    if (t > 5.0) {
      max_height_error_m =
          std::max(max_height_error_m,
                   std::abs(ekf.output().pos_ned_m.z() - scenario.truthAt(t).pos_ned_m.z()));
    }
  }
  std::printf("[baro step 15 m] max height error %.3g m, baro resets %u\n", max_height_error_m,
              ekf.status().baro_resets);
  EXPECT_EQ(ekf.status().baro_resets, 1u);
  EXPECT_GT(ekf.status().baro.rejected, 0u);
  // Fused again after the reset: most of the remaining ~17 s of samples at 50 Hz.
  EXPECT_GT(ekf.status().baro.accepted, accepted_at_step + 500u);
  EXPECT_LE(max_height_error_m, 0.5);
}

struct BiasStepResult {
  double max_att_err_deg = 0.0;      // from the step on
  double max_pos_err_m = 0.0;        // from the step on
  double gyro_bias_err_radps = 0.0;  // |estimate - truth| at the end
  double accel_bias_err_mps2 = 0.0;
  std::uint32_t adaptations = 0;
};

// The circle with both IMU biases stepping at 25 s in level flight; the truth biases are
// reconstructed as estimate minus the error the filter would have had without the step.
BiasStepResult flyBiasStep(const EkfConfig& config, const Vector3d& gyro_step_radps,
                           const Vector3d& accel_step_mps2, double end_s) {
  SimConfig sim;
  sim.seed = 3;
  sim.duration_s = end_s;
  sim.imu_bias_step_time_s = 25.0;
  sim.gyro_bias_step_radps = gyro_step_radps;
  sim.accel_bias_step_mps2 = accel_step_mps2;
  SimConfig nominal = sim;
  nominal.imu_bias_step_time_s = -1.0;
  Ekf ekf(config);
  Ekf reference(config);  // same noise, no step: its bias estimate carries the rest
  Scenario scenario(sim);
  Scenario reference_scenario(nominal);
  BiasStepResult r;
  while (scenario.step(ekf) && reference_scenario.step(reference)) {
    if (scenario.timeS() < 25.0) continue;
    r.max_att_err_deg =
        std::max(r.max_att_err_deg,
                 test::attitudeErrorRad(ekf.output().att, scenario.truthNow().att) * kRadToDeg);
    r.max_pos_err_m =
        std::max(r.max_pos_err_m, (ekf.output().pos_ned_m - scenario.truthNow().pos_ned_m).norm());
  }
  const NominalState& x = ekf.horizon_state();
  const NominalState& x0 = reference.horizon_state();
  r.gyro_bias_err_radps = (x.gyro_bias_radps - x0.gyro_bias_radps - gyro_step_radps).norm();
  r.accel_bias_err_mps2 = (x.accel_bias_mps2 - x0.accel_bias_mps2 - accel_step_mps2).norm();
  r.adaptations = ekf.status().bias_adaptations;
  return r;
}

// A 2 deg/s gyro bias step on all axes in level flight: the innovation monitor opens the bias
// covariance and the filter learns the step within seconds; with the adaptation disabled the
// bias random walk alone needs far longer and the attitude error grows twice as large.
TEST(Ekf, LearnsAGyroBiasStepWithinSecondsByInnovationDrivenAdaptation) {
  const Vector3d step = Vector3d::Constant(2.0 / kRadToDeg);
  SimConfig sim;
  EkfConfig adaptive = test::matchedEkfConfig(sim);
  EkfConfig fixed = adaptive;
  fixed.bias_adapt_on = 1e9;  // never
  const BiasStepResult a = flyBiasStep(adaptive, step, Vector3d::Zero(), 30.0);
  const BiasStepResult f = flyBiasStep(fixed, step, Vector3d::Zero(), 30.0);
  std::printf(
      "[gyro bias step 2 deg/s, 5 s after] adaptive: att err max %.2f deg, pos err max %.3f m, "
      "bias err %.4f rad/s, %u adaptations; fixed: att %.2f deg, pos %.3f m, bias err %.4f\n",
      a.max_att_err_deg, a.max_pos_err_m, a.gyro_bias_err_radps, a.adaptations, f.max_att_err_deg,
      f.max_pos_err_m, f.gyro_bias_err_radps);
  EXPECT_GE(a.adaptations, 1u);
  EXPECT_LE(a.gyro_bias_err_radps, 0.1 * step.norm());
  EXPECT_GT(f.gyro_bias_err_radps, 0.3 * step.norm());
  EXPECT_LT(a.max_att_err_deg, 0.5 * f.max_att_err_deg);
}

TEST(Ekf, LearnsAnAccelerometerBiasStepWithinSecondsByInnovationDrivenAdaptation) {
  const Vector3d step = Vector3d::Constant(0.5);
  SimConfig sim;
  EkfConfig adaptive = test::matchedEkfConfig(sim);
  EkfConfig fixed = adaptive;
  fixed.bias_adapt_on = 1e9;
  const BiasStepResult a = flyBiasStep(adaptive, Vector3d::Zero(), step, 30.0);
  const BiasStepResult f = flyBiasStep(fixed, Vector3d::Zero(), step, 30.0);
  std::printf(
      "[accel bias step 0.5 m/s^2, 5 s after] adaptive: pos err max %.3f m, bias err %.3f m/s^2, "
      "%u adaptations; fixed: pos err max %.3f m, bias err %.3f m/s^2\n",
      a.max_pos_err_m, a.accel_bias_err_mps2, a.adaptations, f.max_pos_err_m,
      f.accel_bias_err_mps2);
  EXPECT_GE(a.adaptations, 1u);
  EXPECT_LE(a.accel_bias_err_mps2, 0.2 * step.norm());
  EXPECT_GT(f.accel_bias_err_mps2, step.norm());
  EXPECT_LT(a.max_pos_err_m, 0.25 * f.max_pos_err_m);
}

// Clipped accelerometer samples (a vibration burst) are counted, flagged for clipping_hold_s
// and propagated with the clipped-sample noise: the velocity covariance ends far larger than
// after the same samples unclipped, so GNSS takes over; the health shows degraded.
TEST(Ekf, FlagsAndDeweightsClippedAccelerometerSamples) {
  SimConfig sim;
  sim.seed = 5;
  sim.duration_s = 20.0;
  const EkfConfig config = test::matchedEkfConfig(sim);
  Ekf clean(config);
  Ekf clipped(config);
  Scenario a(sim);
  Scenario b(sim);
  while (a.step(clean) && b.step(clipped)) {
  }
  ASSERT_EQ(clipped.status().health, EkfHealth::kOk);
  EXPECT_FALSE(clipped.status().accel_clipping);
  // 0.3 s of samples, clipped in one filter only (0.18 s of them reach the fusion horizon).
  ImuSample s;
  const std::uint64_t t0 = clipped.output().time_us + 2500;
  for (int i = 0; i < 120; ++i) {
    s.time_us = t0 + static_cast<std::uint64_t>(i) * 2500;
    s.accel_mps2 = Vector3d(kGravity_mps2, 0.0, 0.0);
    s.accel_clipped = false;
    clean.update(s);
    s.accel_clipped = true;
    clipped.update(s);
  }
  EXPECT_EQ(clipped.status().accel_clipped, 120u);
  EXPECT_EQ(clean.status().accel_clipped, 0u);
  EXPECT_TRUE(clipped.status().accel_clipping);
  EXPECT_EQ(clipped.status().health, EkfHealth::kDegraded);
  EXPECT_GT(clipped.covariance()(kVel, kVel), 10.0 * clean.covariance()(kVel, kVel));
  // Unclipped again: the flag clears after clipping_hold_s.
  for (int i = 120; i < 120 + 400; ++i) {
    s.time_us = t0 + static_cast<std::uint64_t>(i) * 2500;
    s.accel_clipped = false;
    clipped.update(s);
  }
  EXPECT_FALSE(clipped.status().accel_clipping);
}

// Wilson-Hilferty approximation of the chi-square quantile (dof k, standard normal z).
double chiSquareQuantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

TEST(Ekf, NeesOfPositionVelocityAttitudeIsConsistentOverMonteCarloSeeds) {
  constexpr int kSeeds = 20;
  constexpr double kStart = 12.0, kEnd = 40.0, kEvery = 0.25;
  const int n_samples = static_cast<int>((kEnd - kStart) / kEvery) + 1;
  std::vector<double> nees_sum(n_samples, 0.0);
  double worst_pos_rms = 0.0, worst_vel_rms = 0.0, worst_att_rms = 0.0;
  int seeds_adapting = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SimConfig sim;
    sim.seed = 100 + seed;
    sim.duration_s = kEnd + 0.2;
    Ekf ekf(test::matchedEkfConfig(sim));
    int next = 0;
    ErrorStats out_err;
    run(sim, ekf, [&](const Ekf& f, const Scenario& s) {
      if (s.timeS() >= 15.0) out_err.add(f.output(), s.truthNow());
      const double th = static_cast<double>(f.status().horizon_time_us) * 1e-6;
      if (next >= n_samples || th + 1e-9 < kStart + next * kEvery) return;
      const TruthPoint truth = s.truthAt(th);
      const NominalState& x = f.horizon_state();
      Eigen::Matrix<double, 9, 1> e;
      e << truth.pos_ned_m - x.pos_ned_m, truth.vel_ned_mps - x.vel_ned_mps,
          quat_log(truth.att * x.att.conjugate());
      const Eigen::Matrix<double, 9, 9> P9 = f.covariance().topLeftCorner<9, 9>();
      nees_sum[next] += e.dot(P9.llt().solve(e));
      ++next;
    });
    ASSERT_EQ(next, n_samples);
    seeds_adapting += ekf.status().bias_adaptations > 0 ? 1 : 0;
    worst_pos_rms = std::max(worst_pos_rms, out_err.posRms());
    worst_vel_rms = std::max(worst_vel_rms, out_err.velRms());
    worst_att_rms = std::max(worst_att_rms, out_err.attRmsDeg());
  }
  std::printf(
      "[%d seeds, 15-40 s] worst output RMS: pos %.4f m, vel %.4f m/s, att %.3f deg; bias "
      "adaptation on in %d seeds\n",
      kSeeds, worst_pos_rms, worst_vel_rms, worst_att_rms, seeds_adapting);
  EXPECT_LE(worst_pos_rms, 0.05);
  EXPECT_LE(worst_vel_rms, 0.05);
  EXPECT_LE(worst_att_rms, 1.0);
  const double lo = chiSquareQuantile(9.0 * kSeeds, -1.95996) / kSeeds;
  const double hi = chiSquareQuantile(9.0 * kSeeds, 1.95996) / kSeeds;
  int inside = 0;
  double grand = 0.0;
  for (double s : nees_sum) {
    const double avg = s / kSeeds;
    inside += (avg >= lo && avg <= hi) ? 1 : 0;
    grand += avg;
  }
  grand /= n_samples;
  const double grand_lo =
      chiSquareQuantile(9.0 * kSeeds * n_samples, -1.95996) / (kSeeds * n_samples);
  std::printf("[NEES 9-dof, %d seeds] mean %.2f, per-time 95%% band [%.2f, %.2f], %d/%d inside\n",
              kSeeds, grand, lo, hi, inside, n_samples);
  // Samples 0.25 s apart are correlated, so the time average is judged against the per-time
  // band (wider than the band of an average of independent samples, whose lower end is
  // grand_lo) and most individual times must lie inside the band.
  // The bias adaptation is for model breaks, not for nominal noise: no more than one false
  // alarm in the 20 nominal flights.
  EXPECT_LE(seeds_adapting, 1);
  EXPECT_GT(grand_lo, lo);
  EXPECT_GE(grand, lo);
  EXPECT_LE(grand, hi);
  EXPECT_GE(inside, static_cast<int>(0.85 * n_samples));
}

TEST(Ekf, CovarianceStaysSymmetricPositiveDefiniteAndBadSamplesAreRejected) {
  SimConfig sim;
  sim.seed = 4;
  sim.duration_s = 42.0;
  sim.gnss_outage_start_s = 25.0;
  sim.gnss_outage_end_s = 30.0;
  sim.gnss_spike_time_s = 35.0;
  sim.imu_nan_time_s = 20.0;
  Ekf ekf(test::matchedEkfConfig(sim));
  Scenario scenario(sim);
  bool symmetric = true, pos_def = true, finite = true;
  double min_eig = 1e9, max_err_after_nan = 0.0;
  int steps = 0;
  while (scenario.step(ekf)) {
    const Covariance& P = ekf.covariance();
    symmetric = symmetric && (P - P.transpose()).cwiseAbs().maxCoeff() == 0.0;
    pos_def = pos_def && P.llt().info() == Eigen::Success;
    if (++steps % 20 == 0) {
      min_eig = std::min(min_eig, Eigen::SelfAdjointEigenSolver<Covariance>(P).eigenvalues()(0));
    }
    const EkfOutput& o = ekf.output();
    finite = finite && o.pos_ned_m.allFinite() && o.vel_ned_mps.allFinite() &&
             o.att.coeffs().allFinite() && o.rate_body_radps.allFinite() &&
             o.specific_force_body_mps2.allFinite() && o.pos_std_m.allFinite();
    const double t = scenario.timeS();
    if (t > 20.5 && t < 25.0) {
      max_err_after_nan =
          std::max(max_err_after_nan, (o.pos_ned_m - scenario.truthNow().pos_ned_m).norm());
    }
    if (std::abs(t - 21.0) < 1e-9) {  // non-finite samples of every other sensor
      const std::uint64_t now = ekf.output().time_us;
      GnssSample g;
      g.time_us = now - 1000;
      g.pos_ned_m = Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0);
      g.vel_ned_mps = Vector3d(0, std::numeric_limits<double>::quiet_NaN(), 0);
      ekf.push_gnss(g);
      ekf.push_baro(BaroSample{now - 500, std::numeric_limits<double>::quiet_NaN()});
      ekf.push_mag(MagSample{now - 500, Vector3d(0, std::numeric_limits<double>::infinity(), 0)});
    }
  }
  EXPECT_TRUE(symmetric);
  EXPECT_TRUE(pos_def);
  EXPECT_GT(min_eig, 0.0);
  EXPECT_TRUE(finite);
  EXPECT_EQ(ekf.status().imu_rejected_nan, 1u);
  EXPECT_EQ(ekf.status().gnss_pos.invalid, 1u);
  EXPECT_EQ(ekf.status().baro.invalid, 1u);
  EXPECT_EQ(ekf.status().mag.invalid, 1u);
  EXPECT_EQ(ekf.status().covariance_resets, 0u);
  EXPECT_LT(max_err_after_nan, 0.1);
}

TEST(Ekf, DelayedStateFusionBeatsFusingLateGnssAsIfCurrent) {
  SimConfig sim;
  sim.seed = 5;
  sim.duration_s = 45.0;
  SimConfig naive = sim;
  naive.gnss_stamp_at_arrival = true;
  const auto rms = [](const SimConfig& cfg, std::uint32_t* rejected) {
    Ekf ekf(test::matchedEkfConfig(cfg));
    ErrorStats e;
    run(cfg, ekf, [&](const Ekf& f, const Scenario& s) {
      if (s.timeS() >= 15.0) e.add(f.output(), s.truthNow());
    });
    *rejected = ekf.status().gnss_pos.rejected;
    return e;
  };
  std::uint32_t rej_ok = 0, rej_naive = 0;
  const ErrorStats ok = rms(sim, &rej_ok);
  const ErrorStats bad = rms(naive, &rej_naive);
  std::printf(
      "[latency 100 ms] pos RMS: time-of-validity fusion %.4f m, as-if-current %.4f m "
      "(GNSS rejected %u vs %u)\n",
      ok.posRms(), bad.posRms(), rej_ok, rej_naive);
  EXPECT_LE(ok.posRms(), 0.05);
  EXPECT_GT(bad.posRms(), 5.0 * ok.posRms());
}

}  // namespace
}  // namespace apflight::ekf
