// SPDX-License-Identifier: BSD-3-Clause
// GNSS model: latency (the sample published at t describes t - latency), rate, noise statistics,
// outage, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sensors/gnss.hpp"

namespace apflight::sitl::sensors {
namespace {

// A known trajectory to sample: p(t) = (3 t, sin t, -t^2 / 2), v = p'.
VehicleTruth truth_at(std::uint64_t us) {
  const double t = 1e-6 * static_cast<double>(us);
  VehicleTruth v;
  v.time_us = us;
  v.position_ned_m = Eigen::Vector3d(3.0 * t, std::sin(t), -0.5 * t * t);
  v.velocity_ned_mps = Eigen::Vector3d(3.0, std::cos(t), -t);
  return v;
}

TEST(Gnss, SamplePublishedAtTDescribesTMinusLatency) {
  GnssParams p;
  p.noise = GnssNoise::ideal();
  p.latency_s = 0.1;
  Gnss gnss(p);
  int count = 0;
  for (std::uint64_t us = 0; us <= 5000000; us += 500) {  // 2 kHz physics for 5 s
    if (auto s = gnss.update(truth_at(us))) {
      EXPECT_EQ(s->timestamp_us, us);
      EXPECT_EQ(s->time_of_validity_us + 100000u, us);
      const VehicleTruth then = truth_at(us - 100000u);
      EXPECT_EQ(s->position_ned_m, then.position_ned_m);
      EXPECT_EQ(s->velocity_ned_mps, then.velocity_ned_mps);
      // ... and not the current state (the test would be vacuous for a still vehicle).
      EXPECT_GT((s->position_ned_m - truth_at(us).position_ned_m).norm(), 0.2);
      EXPECT_EQ(s->fix_type, GnssFixType::kRtkFixed);
      ++count;
    }
  }
  EXPECT_EQ(count, 50);  // 10 Hz over 5 s; the first one appears at 0.1 s
}

TEST(Gnss, ZeroLatencyPublishesImmediately) {
  GnssParams p;
  p.noise = GnssNoise::ideal();
  p.latency_s = 0.0;
  Gnss gnss(p);
  auto s = gnss.update(truth_at(0));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->time_of_validity_us, 0u);
}

TEST(Gnss, NoiseStdMatchesParameters) {
  GnssParams p;
  p.latency_s = 0.0;
  p.rate_hz = 1000.0;
  Gnss gnss(p);
  std::vector<double> e[6];
  for (std::uint64_t us = 0; us < 20000000; us += 1000) {
    if (auto s = gnss.update(truth_at(us))) {
      const VehicleTruth t = truth_at(us);
      for (int i = 0; i < 3; ++i) {
        e[i].push_back(s->position_ned_m(i) - t.position_ned_m(i));
        e[3 + i].push_back(s->velocity_ned_mps(i) - t.velocity_ned_mps(i));
      }
    }
  }
  const double expected[6] = {
      p.noise.horizontal_position_sigma_m, p.noise.horizontal_position_sigma_m,
      p.noise.vertical_position_sigma_m,   p.noise.velocity_sigma_mps,
      p.noise.velocity_sigma_mps,          p.noise.velocity_sigma_mps};
  for (int i = 0; i < 6; ++i) {
    double m = 0.0, v = 0.0;
    for (double x : e[i]) m += x;
    m /= static_cast<double>(e[i].size());
    for (double x : e[i]) v += (x - m) * (x - m);
    const double sd = std::sqrt(v / static_cast<double>(e[i].size() - 1));
    EXPECT_NEAR(sd, expected[i], 0.1 * expected[i]) << i;
    EXPECT_NEAR(m, 0.0, 4.0 * expected[i] / std::sqrt(static_cast<double>(e[i].size()))) << i;
  }
}

TEST(Gnss, OutageReportsNoFix) {
  GnssParams p;
  Gnss gnss(p);
  int no_fix = 0, fix = 0;
  for (std::uint64_t us = 0; us <= 3000000; us += 500) {
    gnss.set_outage(us >= 1000000 && us < 2000000);
    if (auto s = gnss.update(truth_at(us))) {
      const bool valid_during_outage =
          s->time_of_validity_us >= 1000000 && s->time_of_validity_us < 2000000;
      if (valid_during_outage) {
        EXPECT_EQ(s->fix_type, GnssFixType::kNoFix);
        EXPECT_EQ(s->satellites_used, 0);
        EXPECT_TRUE(s->position_ned_m.allFinite());
        EXPECT_GT(s->horizontal_accuracy_m, 100.0);
        ++no_fix;
      } else {
        EXPECT_EQ(s->fix_type, GnssFixType::kRtkFixed);
        ++fix;
      }
    }
  }
  EXPECT_EQ(no_fix, 10);
  EXPECT_EQ(fix, 20);
}

// RTK float (fault injection): the position noise and the reported accuracy rise to the
// degraded figure, the fix type says so, and both return to RTK fixed afterwards.
TEST(Gnss, DegradedPositionReportsRtkFloatWithItsNoise) {
  GnssParams p;
  p.latency_s = 0.0;
  p.rate_hz = 1000.0;
  Gnss gnss(p);
  gnss.set_degraded_position_std(0.5);
  double sq = 0.0;
  int n = 0;
  for (std::uint64_t us = 0; us < 4000000; us += 1000) {
    if (auto s = gnss.update(truth_at(us))) {
      EXPECT_EQ(s->fix_type, GnssFixType::kRtkFloat);
      EXPECT_DOUBLE_EQ(s->horizontal_accuracy_m, 0.5);
      EXPECT_DOUBLE_EQ(s->vertical_accuracy_m, 0.5);
      sq += (s->position_ned_m - truth_at(us).position_ned_m).squaredNorm();
      n += 3;
    }
  }
  EXPECT_NEAR(std::sqrt(sq / n), 0.5, 0.05);
  gnss.set_degraded_position_std(0.0);
  auto s = gnss.update(truth_at(4000000));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->fix_type, GnssFixType::kRtkFixed);
  EXPECT_DOUBLE_EQ(s->horizontal_accuracy_m, p.noise.horizontal_position_sigma_m);
}

TEST(Gnss, DeterministicForASeed) {
  GnssParams p;
  Gnss a(p), b(p);
  p.seed = 77;
  Gnss c(p);
  bool differs = false;
  for (std::uint64_t us = 0; us <= 2000000; us += 500) {
    auto sa = a.update(truth_at(us));
    auto sb = b.update(truth_at(us));
    auto sc = c.update(truth_at(us));
    ASSERT_EQ(sa.has_value(), sb.has_value());
    if (sa) {
      ASSERT_EQ(sa->position_ned_m, sb->position_ned_m);
      ASSERT_EQ(sa->velocity_ned_mps, sb->velocity_ned_mps);
      differs = differs || sa->position_ned_m != sc->position_ned_m;
    }
  }
  EXPECT_TRUE(differs);
}

TEST(Gnss, InvalidParamsReported) {
  GnssParams p;
  p.latency_s = -0.1;
  EXPECT_NE(gnss_params_error(p), nullptr);
  p = GnssParams{};
  p.latency_s = 10.0;  // 100 solutions in flight at 10 Hz: more than the queue holds
  EXPECT_NE(gnss_params_error(p), nullptr);
  EXPECT_EQ(gnss_params_error(GnssParams{}), nullptr);
}

}  // namespace
}  // namespace apflight::sitl::sensors
