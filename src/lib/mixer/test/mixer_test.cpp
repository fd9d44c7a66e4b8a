// SPDX-License-Identifier: BSD-3-Clause
#include "mixer/mixer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using apflight::mixer::kMomentX;
using apflight::mixer::kMomentY;
using apflight::mixer::kMomentZ;
using apflight::mixer::kThrust;
using apflight::mixer::Mixer;
using apflight::mixer::MixerConfig;
using apflight::mixer::MotorThrusts;
using apflight::mixer::Wrench;

namespace {
bool no_flags(const apflight::mixer::SaturationFlags& s) {
  return !s.any();
}
}  // namespace

TEST(Mixer, EffectivenessMatchesModelByHand) {
  const Mixer m;
  Eigen::Matrix4d expected;
  expected << 1, 1, 1, 1,            //
      0.016, -0.016, -0.016, 0.016,  //
      0.10, -0.10, 0.10, -0.10,      //
      -0.23, -0.23, 0.23, 0.23;
  EXPECT_TRUE(m.effectiveness().isApprox(expected, 1e-15));
  EXPECT_TRUE((m.allocation() * m.effectiveness()).isIdentity(1e-12));
  // Hand inverse, motor 1: F/4 + Mx/(4 c_M) + My/(4 d_z) - Mz/(4 d_y).
  const Wrench w(20.0, 0.05, 0.3, -0.4);
  const auto out = m.mix(w);
  EXPECT_NEAR(out.thrust_n[0], 5.0 + 0.05 / 0.064 + 0.3 / 0.4 + 0.4 / 0.92, 1e-12);
}

TEST(Mixer, PaperSpinPatternIsSingularAndRejected) {
  MixerConfig c;
  c.spin_sign = {1.0, 1.0, -1.0, -1.0};  // as printed in eq. (thrust-model)
  Mixer m;
  EXPECT_FALSE(m.configure(c));
  EXPECT_TRUE(m.configure(MixerConfig{}));
  c = MixerConfig{};
  c.min_thrust_n = 13.0;
  EXPECT_FALSE(m.configure(c));
  c = MixerConfig{};
  c.d_y_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(m.configure(c));
}

TEST(Mixer, ExactInverseWhenUnsaturated) {
  const Mixer m;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.01, 11.99);
  for (int k = 0; k < 2000; ++k) {
    const MotorThrusts f(u(rng), u(rng), u(rng), u(rng));
    const Wrench w = m.effectiveness() * f;
    const auto out = m.mix(w);
    ASSERT_TRUE(out.thrust_n.isApprox(f, 1e-10))
        << out.thrust_n.transpose() << " vs " << f.transpose();
    ASSERT_TRUE(no_flags(out.saturation));
    ASSERT_TRUE(out.achieved.isApprox(w, 1e-10));
  }
}

TEST(Mixer, ThrustGivesBeforeTiltHigh) {
  const Mixer m;
  const Wrench w(60.0, 0.0, 0.4, -0.6);  // 60 N > 4 x 12 N
  const auto out = m.mix(w);
  EXPECT_NEAR(out.achieved[kMomentY], 0.4, 1e-9);
  EXPECT_NEAR(out.achieved[kMomentZ], -0.6, 1e-9);
  EXPECT_LT(out.achieved[kThrust], 48.0);
  EXPECT_TRUE(out.saturation.upper[kThrust]);
  EXPECT_FALSE(out.saturation.upper[kMomentY] || out.saturation.lower[kMomentY]);
  EXPECT_FALSE(out.saturation.upper[kMomentZ] || out.saturation.lower[kMomentZ]);
  // Thrust is the largest possible with the tilt moment kept: some motor sits at max.
  EXPECT_NEAR(out.thrust_n.maxCoeff(), 12.0, 1e-12);
}

TEST(Mixer, ThrustGivesBeforeTiltLow) {
  const Mixer m;
  const Wrench w(0.0, 0.0, -0.5, 0.8);  // zero thrust but a tilt moment
  const auto out = m.mix(w);
  EXPECT_NEAR(out.achieved[kMomentY], -0.5, 1e-9);
  EXPECT_NEAR(out.achieved[kMomentZ], 0.8, 1e-9);
  EXPECT_TRUE(out.saturation.lower[kThrust]);
  EXPECT_NEAR(out.thrust_n.minCoeff(), 0.0, 1e-12);
  // minimal extra thrust: |My|/(4 d_z) + |Mz|/(4 d_y) on the most loaded motor, times 4
  EXPECT_NEAR(out.achieved[kThrust], 4.0 * (0.5 / 0.4 + 0.8 / 0.92), 1e-9);
}

TEST(Mixer, SpinAxisGivesFirst) {
  const Mixer m;
  const Wrench w(20.0, 0.5, 0.3, 0.2);  // Mx = 0.5 N m needs ~7.8 N differential per motor
  const auto out = m.mix(w);
  EXPECT_NEAR(out.achieved[kThrust], 20.0, 1e-9);
  EXPECT_NEAR(out.achieved[kMomentY], 0.3, 1e-9);
  EXPECT_NEAR(out.achieved[kMomentZ], 0.2, 1e-9);
  EXPECT_GT(out.achieved[kMomentX], 0.0);
  EXPECT_LT(out.achieved[kMomentX], 0.5);
  EXPECT_TRUE(out.saturation.upper[kMomentX]);
  EXPECT_FALSE(out.saturation.upper[kThrust] || out.saturation.lower[kThrust]);
  // the spin moment is the largest that fits: one motor touches a limit
  const bool at_limit =
      std::abs(out.thrust_n.maxCoeff() - 12.0) < 1e-9 || out.thrust_n.minCoeff() < 1e-9;
  EXPECT_TRUE(at_limit);
}

TEST(Mixer, OversizedTiltKeepsDirection) {
  const Mixer m;
  const Wrench w(20.0, 0.1, 3.0, -4.0);  // far beyond authority
  const auto out = m.mix(w);
  EXPECT_NEAR(out.achieved[kMomentY] / out.achieved[kMomentZ], 3.0 / -4.0, 1e-9);
  EXPECT_TRUE(out.saturation.upper[kMomentY]);
  EXPECT_TRUE(out.saturation.lower[kMomentZ]);
  // full motor range is used by the tilt pair
  EXPECT_NEAR(out.thrust_n.maxCoeff() - out.thrust_n.minCoeff(), 12.0, 1e-9);
}

TEST(Mixer, IdleThrustFloor) {
  MixerConfig c;
  c.min_thrust_n = 0.6;
  Mixer m;
  ASSERT_TRUE(m.configure(c));
  const auto out = m.mix(Wrench::Zero());
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(out.thrust_n[i], 0.6);
  EXPECT_TRUE(out.saturation.lower[kThrust]);
}

TEST(Mixer, PropertyFiniteAndInRangeForAnyInput) {
  MixerConfig c;
  c.min_thrust_n = 0.3;
  Mixer m;
  ASSERT_TRUE(m.configure(c));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double big = std::numeric_limits<double>::max();
  const double specials[] = {nan, inf, -inf, big, -big, 1e300, -1e300, 0.0, -0.0, 1e-300};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 14);
  for (int k = 0; k < 20000; ++k) {
    Wrench w;
    for (int i = 0; i < 4; ++i) {
      const int p = pick(rng);
      w[i] = p < 10 ? specials[p] : u(rng) * std::pow(10.0, p - 10);
    }
    const auto out = m.mix(w);
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(std::isfinite(out.thrust_n[i])) << w.transpose();
      ASSERT_GE(out.thrust_n[i], 0.3);
      ASSERT_LE(out.thrust_n[i], 12.0);
      ASSERT_TRUE(std::isfinite(out.achieved[i]));
    }
    ASSERT_TRUE(out.achieved.isApprox(m.effectiveness() * out.thrust_n, 1e-12));
    const bool any_bad = !w.allFinite();
    ASSERT_EQ(out.input_invalid, any_bad);
  }
}

TEST(Mixer, NanComponentIsTreatedAsZero) {
  const Mixer m;
  const Wrench w(20.0, std::numeric_limits<double>::quiet_NaN(), 0.2, 0.1);
  const auto out = m.mix(w);
  EXPECT_TRUE(out.input_invalid);
  EXPECT_NEAR(out.achieved[kMomentX], 0.0, 1e-12);
  EXPECT_NEAR(out.achieved[kThrust], 20.0, 1e-9);
  EXPECT_NEAR(out.achieved[kMomentY], 0.2, 1e-9);
}

// Independent check of the lexicographic optimum: a brute-force scan over the Mx fraction shows
// that no more tilt (stage 1) and no collective closer to the demand (stage 2) was possible.
TEST(Mixer, PrioritisedOptimumAgainstBruteForce) {
  const Mixer m;
  const Eigen::Matrix4d& a = m.allocation();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto feasible_for_some_lam = [&](double k, double c, const Wrench& w, bool c_free) {
    for (int s = 0; s <= 2000; ++s) {
      const double lam = s / 2000.0;
      const MotorThrusts f = k * (a.col(2) * w[2] + a.col(3) * w[3]) + lam * a.col(1) * w[1];
      if (c_free) {
        if (f.maxCoeff() - f.minCoeff() <= 12.0) return true;
      } else if ((f.array() + c).minCoeff() >= 0.0 && (f.array() + c).maxCoeff() <= 12.0) {
        return true;
      }
    }
    return false;
  };
  int saturated = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Wrench w(30.0 + 30.0 * u(rng), 0.6 * u(rng), 4.0 * u(rng), 8.0 * u(rng));
    const auto out = m.mix(w);
    const double k =
        std::abs(w[2]) > std::abs(w[3]) ? out.achieved[2] / w[2] : out.achieved[3] / w[3];
    ASSERT_GE(k, -1e-9);
    ASSERT_LE(k, 1.0 + 1e-9);
    if (k < 1.0 - 1e-6) {
      ++saturated;
      ASSERT_FALSE(feasible_for_some_lam(k + 2e-3, 0.0, w, true)) << w.transpose();
    }
    const double c = out.achieved[0] / 4.0;
    const double c_des = w[0] / 4.0;
    if (std::abs(c - c_des) > 1e-6) {
      const double closer = c + (c_des > c ? 2e-3 : -2e-3);
      ASSERT_FALSE(feasible_for_some_lam(k, closer, w, false)) << w.transpose();
    }
    // the Mx fraction kept is in [0, 1] with the demanded sign
    const double lam = std::abs(w[1]) > 1e-12 ? out.achieved[1] / w[1] : 1.0;
    ASSERT_GE(lam, -1e-9);
    ASSERT_LE(lam, 1.0 + 1e-9);
  }
  EXPECT_GT(saturated, 50);  // the sample actually exercises the saturated branch
}
