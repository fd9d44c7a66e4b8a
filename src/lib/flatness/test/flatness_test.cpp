// SPDX-License-Identifier: BSD-3-Clause
// Heap-allocation check: Eigen reports any allocation through eigen_assert, which Release
// builds compile out, so route it to a flag that the NoHeapAllocation test reads.
#define EIGEN_RUNTIME_NO_MALLOC
namespace {
bool g_eigen_assert_failed = false;
}
#define eigen_assert(x)                     \
  do {                                      \
    if (!(x)) g_eigen_assert_failed = true; \
  } while (0)

#include "flatness/flatness.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "constants/constants.hpp"

namespace {

using apflight::flatness::FlatnessConfig;
using apflight::flatness::FlatState;
using apflight::flatness::forward;
using apflight::flatness::forward_with_jacobian;
using apflight::flatness::PhiCoefficients;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

using Outputs = Eigen::Matrix<double, 6, 1>;

Outputs planner_outputs(const FlatState<double>& s) {
  Outputs o;
  o << s.tangential_acc_mps2, s.ap_sx, s.omega_b_radps, s.thrust_acc_mps2;
  return o;
}

Outputs outputs_at(const Eigen::Matrix<double, 9, 1>& vaj, const FlatnessConfig& cfg) {
  return planner_outputs(
      forward<double>(vaj.segment<3>(0), vaj.segment<3>(3), vaj.segment<3>(6), cfg));
}

// Fourth-order (Richardson) central difference of f along coordinate c.
template <class F>
auto central_difference(const F& f, const Eigen::Matrix<double, 9, 1>& x0, int c, double h) {
  auto at = [&](double dx) {
    Eigen::Matrix<double, 9, 1> x = x0;
    x(c) += dx;
    return f(x);
  };
  return ((8.0 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12.0 * h)).eval();
}

bool all_finite(const FlatState<double>& s) {
  return s.x_s.allFinite() && s.y_s.allFinite() && s.z_s.allFinite() && std::isfinite(s.ap_sx) &&
         std::isfinite(s.ap_sz) && std::isfinite(s.ap_dot_sx) && std::isfinite(s.ap_dot_sz) &&
         s.omega_s.allFinite() && std::isfinite(s.speed_mps) &&
         std::isfinite(s.tangential_acc_mps2) && std::isfinite(s.alpha_rad) &&
         std::isfinite(s.alpha_dot_radps) && s.R_b.allFinite() &&
         std::isfinite(s.thrust_acc_mps2) && s.omega_b_radps.allFinite();
}

double rotation_angle_deg(const Matrix3d& r) {
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / kPi;
}

Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector3d u(n(rng), n(rng), n(rng));
  return u.normalized();
}

// A "general" phi model: all four coefficients non-zero (values of the order of the airframes').
FlatnessConfig general_config() {
  FlatnessConfig cfg;
  cfg.phi = PhiCoefficients{-0.0144, 0.012, 0.021, -0.1441};
  return cfg;
}

TEST(Flatness, PlannerPhiMatchesFlatPlate) {
  const PhiCoefficients phi = apflight::flatness::planner_phi();
  EXPECT_NEAR(phi.phi33, -0.5 * 1.225 * 0.24 * 1.28 / 2.0, 1e-15);
  EXPECT_NEAR(phi.phi33, -0.0941, 5e-5);
  EXPECT_NEAR(PhiCoefficients{}.phi33, phi.phi33, 5e-5);
  EXPECT_EQ(phi.phi11, 0.0);
  EXPECT_EQ(phi.phi31, 0.0);
  EXPECT_DOUBLE_EQ(apflight::flatness::planner_phi(1.0, 0.5, 1.0, 1.0).phi33, -0.25);
}

TEST(Flatness, ConfigValidation) {
  EXPECT_TRUE(apflight::flatness::is_valid(FlatnessConfig{}));
  FlatnessConfig bad;
  bad.rate_reg_speed_mps = 0.0;
  EXPECT_FALSE(apflight::flatness::is_valid(bad));
  bad = FlatnessConfig{};
  bad.phi.phi33 = std::nan("");
  EXPECT_FALSE(apflight::flatness::is_valid(bad));
  // Even an invalid config never produces NaN.
  bad = FlatnessConfig{};
  bad.direction_blend_speed_mps = 0.0;
  bad.lateral_blend_acc_mps2 = 0.0;
  bad.rate_reg_speed_mps = 0.0;
  bad.rate_reg_lateral_acc_mps2 = 0.0;
  bad.alpha_reg_acc_mps2 = 0.0;
  for (const Vector3d& v : {Vector3d(0, 0, 0), Vector3d(1e-3, 0, 0), Vector3d(5, 0, 0)}) {
    EXPECT_TRUE(all_finite(forward<double>(v, Vector3d(1, 0, 0), Vector3d(0, 1, 0), bad)));
  }
}

// Reference: the paper's formulas verbatim (Sec. III-A), valid for V > 0 and lateral a_p != 0.
struct PaperReference {
  Matrix3d R_b;
  Vector3d omega_b;
  double alpha, alpha_dot, thrust, vdot, ap_sx;
};

PaperReference paper_formulas(const Vector3d& v, const Vector3d& a, const Vector3d& j,
                              const PhiCoefficients& phi) {
  const Vector3d g(0, 0, apflight::kGravity_mps2);
  const Vector3d ap = a - g;
  const double V = v.norm();
  const Vector3d xs = v / V;
  const Vector3d lat = (Matrix3d::Identity() - xs * xs.transpose()) * ap;
  const Vector3d zs = -lat / lat.norm();
  const Vector3d ys = zs.cross(xs);
  const double apx = xs.dot(ap), apz = zs.dot(ap);
  const double wz = ys.dot(g) / V;
  const double wy = -zs.dot(a) / V;
  const double wx = (apx * wz - ys.dot(j)) / apz;
  const double apx_dot = xs.dot(j) - wy * apz;
  const double apz_dot = zs.dot(j) + wy * apx;
  const double alpha = std::atan2(phi.phi31 * V * V - apz, apx - phi.phi33 * V * V);
  const double vdot = xs.dot(a);
  const double gamma1 = 2 * V * apx * vdot - V * V * apx_dot;
  const double gamma2 = -2 * V * apz * vdot + V * V * apz_dot;
  const double den = std::pow(apx - phi.phi33 * V * V, 2) + std::pow(phi.phi31 * V * V - apz, 2);
  const double alpha_dot =
      (phi.phi31 * gamma1 + phi.phi33 * gamma2 + (apz * apx_dot - apx * apz_dot)) / den;
  const double c = std::cos(alpha), s = std::sin(alpha);
  PaperReference r;
  Matrix3d Rs;
  Rs << xs, ys, zs;
  Matrix3d SRb;
  SRb << c, 0, s, 0, 1, 0, -s, 0, c;
  r.R_b = Rs * SRb;
  r.omega_b = Vector3d(wx * c - wz * s, wy + alpha_dot, wx * s + wz * c);
  r.alpha = alpha;
  r.alpha_dot = alpha_dot;
  r.thrust = (phi.phi11 * V * V + apx) * c + (phi.phi13 * V * V - apz) * s;  // paper's sign
  r.vdot = vdot;
  r.ap_sx = apx;
  return r;
}

TEST(Flatness, ExactlyThePaperMapAwayFromTheSingularSet) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(1.0, 25.0), acc(-8.0, 8.0), jerk(-30.0, 30.0);
  FlatnessConfig cfg;
  cfg.phi = PhiCoefficients{0.0, 0.0, 0.021, -0.1441};  // phi11 = phi13 = 0: paper a_T form holds
  int compared = 0;
  for (int i = 0; i < 500; ++i) {
    const Vector3d v = speed(rng) * random_unit(rng);
    const Vector3d a(acc(rng), acc(rng), acc(rng));
    const Vector3d j(jerk(rng), jerk(rng), jerk(rng));
    const Vector3d ap = a - Vector3d(0, 0, apflight::kGravity_mps2);
    const double lat = (ap - ap.dot(v.normalized()) * v.normalized()).norm();
    if (lat < 1.0) continue;  // outside the exact region by construction
    const PaperReference ref = paper_formulas(v, a, j, cfg.phi);
    if (!std::isfinite(ref.alpha_dot)) continue;
    const FlatState<double> s = forward<double>(v, a, j, cfg);
    ASSERT_TRUE(s.finite);
    const double scale = 1.0 + ref.omega_b.norm();
    EXPECT_LT((s.R_b - ref.R_b).norm(), 1e-12) << i;
    EXPECT_LT((s.omega_b_radps - ref.omega_b).norm(), 1e-11 * scale) << i;
    EXPECT_NEAR(s.alpha_rad, ref.alpha, 1e-12);
    EXPECT_NEAR(s.alpha_dot_radps, ref.alpha_dot, 1e-11 * (1.0 + std::abs(ref.alpha_dot)));
    EXPECT_NEAR(s.thrust_acc_mps2, ref.thrust, 1e-11);
    EXPECT_NEAR(s.tangential_acc_mps2, ref.vdot, 1e-12);
    EXPECT_NEAR(s.ap_sx, ref.ap_sx, 1e-12);
    ++compared;
  }
  EXPECT_GT(compared, 300);
}

TEST(Flatness, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> cruise(2.0, 22.0), slow(0.0, 1.0), acc(-6.0, 6.0),
      jerk(-20.0, 20.0);
  const double h = 1e-5;  // 4th-order stencil: truncation ~h^4, round-off ~1e-16/h
  double worst = 0.0;
  int n_near_hover = 0;
  for (int i = 0; i < 400; ++i) {
    const FlatnessConfig cfg = (i % 2 == 0) ? FlatnessConfig{} : general_config();
    double V = (i % 4 < 2) ? cruise(rng) : slow(rng);
    if (i % 20 == 2) V = 0.0;                      // exactly at rest
    if (i % 20 == 3) V = 0.02 + 0.02 * slow(rng);  // inside the direction blend
    n_near_hover += V < 1.0;
    const Vector3d v = V * random_unit(rng);
    const Vector3d a = (i % 10 == 4) ? Vector3d::Zero() : Vector3d(acc(rng), acc(rng), acc(rng));
    const Vector3d j(jerk(rng), jerk(rng), jerk(rng));
    const auto jac = forward_with_jacobian(v, a, j, cfg);
    const FlatState<double> plain = forward<double>(v, a, j, cfg);
    EXPECT_LT((planner_outputs(jac.value) - planner_outputs(plain)).norm(), 1e-12);
    EXPECT_LT((jac.value.R_b - plain.R_b).norm(), 1e-14);
    ASSERT_TRUE(jac.d_out_d_vaj.allFinite()) << i;

    Eigen::Matrix<double, 9, 1> x0;
    x0.segment<3>(0) = v;
    x0.segment<3>(3) = a;
    x0.segment<3>(6) = j;
    Eigen::Matrix<double, 6, 9> fd;
    for (int c = 0; c < 9; ++c) {
      fd.col(c) = central_difference(
          [&](const Eigen::Matrix<double, 9, 1>& x) { return outputs_at(x, cfg); }, x0, c, h);
    }
    for (int r = 0; r < 6; ++r) {
      const double err = (jac.d_out_d_vaj.row(r) - fd.row(r)).lpNorm<Eigen::Infinity>();
      const double scale = std::max(1.0, jac.d_out_d_vaj.row(r).lpNorm<Eigen::Infinity>());
      worst = std::max(worst, err / scale);
      EXPECT_LE(err / scale, 1e-6) << "sample " << i << " row " << r << " V=" << V;
    }
  }
  EXPECT_GT(n_near_hover, 150);
  RecordProperty("worst_relative_error", ::testing::PrintToString(worst));
}

// The remaining state (alpha via the fixed-size atan2, speed, S-frame quantities, R_B) also
// differentiates correctly through forward<AutoDiffScalar>.
TEST(Flatness, AutodiffOfFullStateMatchesCentralDifferences) {
  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;
  using Big = Eigen::Matrix<double, 15, 1>;
  auto pack = [](const auto& s, auto value) {
    Big o;
    o << value(s.alpha_rad), value(s.alpha_dot_radps), value(s.speed_mps), value(s.ap_sz),
        value(s.ap_dot_sx), value(s.ap_dot_sz), value(s.R_b(0, 0)), value(s.R_b(1, 0)),
        value(s.R_b(2, 0)), value(s.R_b(0, 1)), value(s.R_b(1, 1)), value(s.R_b(2, 2)),
        value(s.omega_s(0)), value(s.omega_s(1)), value(s.omega_s(2));
    return o;
  };
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> speed(0.0, 20.0), acc(-6.0, 6.0), jerk(-20.0, 20.0);
  const double h = 1e-5;  // 4th-order stencil: truncation ~h^4, round-off ~1e-16/h
  for (int i = 0; i < 200; ++i) {
    const FlatnessConfig cfg = (i % 2 == 0) ? FlatnessConfig{} : general_config();
    Eigen::Matrix<double, 9, 1> x0;
    x0.segment<3>(0) = speed(rng) * (i % 3 == 0 ? 0.05 : 1.0) * random_unit(rng);
    x0.segment<3>(3) = Vector3d(acc(rng), acc(rng), acc(rng));
    x0.segment<3>(6) = Vector3d(jerk(rng), jerk(rng), jerk(rng));
    apflight::flatness::Vec3<Ad> v, a, j;
    for (int k = 0; k < 3; ++k) {
      v(k) = Ad(x0(k), 9, k);
      a(k) = Ad(x0(3 + k), 9, 3 + k);
      j(k) = Ad(x0(6 + k), 9, 6 + k);
    }
    const auto s = forward<Ad>(v, a, j, cfg);
    Eigen::Matrix<double, 15, 9> ad;
    for (int r = 0; r < 15; ++r) {
      const Ad* fields[] = {&s.alpha_rad,  &s.alpha_dot_radps, &s.speed_mps, &s.ap_sz,
                            &s.ap_dot_sx,  &s.ap_dot_sz,       &s.R_b(0, 0), &s.R_b(1, 0),
                            &s.R_b(2, 0),  &s.R_b(0, 1),       &s.R_b(1, 1), &s.R_b(2, 2),
                            &s.omega_s(0), &s.omega_s(1),      &s.omega_s(2)};
      ad.row(r) = fields[r]->derivatives().transpose();
    }
    auto eval = [&](const Eigen::Matrix<double, 9, 1>& x) {
      return pack(forward<double>(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), cfg),
                  [](double d) { return d; });
    };
    for (int c = 0; c < 9; ++c) {
      const Big fd = central_difference(eval, x0, c, h);
      for (int r = 0; r < 15; ++r) {
        EXPECT_NEAR(ad(r, c), fd(r), 1e-6 * std::max(1.0, std::abs(ad(r, c))))
            << "sample " << i << " field " << r << " col " << c;
      }
    }
  }
}

TEST(Flatness, CoordinatedFlightFrame) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> speed(0.05, 25.0), acc(-8.0, 8.0), jerk(-30.0, 30.0);
  for (int i = 0; i < 1000; ++i) {
    const FlatnessConfig cfg = (i % 2 == 0) ? FlatnessConfig{} : general_config();
    const Vector3d v = speed(rng) * random_unit(rng);
    const Vector3d a(acc(rng), acc(rng), acc(rng));
    const Vector3d j(jerk(rng), jerk(rng), jerk(rng));
    const FlatState<double> s = forward<double>(v, a, j, cfg);
    ASSERT_TRUE(all_finite(s));
    EXPECT_LT((s.R_b.transpose() * s.R_b - Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(s.R_b.determinant(), 1.0, 1e-12);
    EXPECT_LT((s.R_b.col(1) - s.y_s).norm(), 1e-15);
    // Zero sideslip: the wing is perpendicular to the velocity; S is right-handed along v.
    EXPECT_NEAR(s.R_b.col(1).dot(v), 0.0, 1e-12 * v.norm());
    EXPECT_NEAR(s.x_s.dot(v), v.norm(), 1e-12 * v.norm());
    EXPECT_LT((s.x_s.cross(s.y_s) - s.z_s).norm(), 1e-12);
    // No side force: a_p lies in the x_s-z_s plane whenever the lateral a_p is resolvable.
    const Vector3d ap = a - Vector3d(0, 0, cfg.gravity_mps2);
    if ((ap - ap.dot(s.x_s) * s.x_s).norm() > cfg.lateral_blend_acc_mps2) {
      EXPECT_NEAR(s.y_s.dot(ap), 0.0, 1e-12 * ap.norm());
      EXPECT_LE(s.ap_sz, 0.0);
    }
    EXPECT_NEAR(s.speed_mps, v.norm(), 1e-12);
  }
}

// Independent check of alpha and a_T: rebuild the forces from the body-frame airflow.
TEST(Flatness, ThrustPlusPhiAeroReconstructsProperAcceleration) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> speed(0.5, 25.0), acc(-8.0, 8.0), jerk(-10.0, 10.0);
  for (const FlatnessConfig& cfg : {FlatnessConfig{}, general_config()}) {
    const PhiCoefficients& phi = cfg.phi;
    for (int i = 0; i < 500; ++i) {
      const Vector3d v = speed(rng) * random_unit(rng);
      const Vector3d a(acc(rng), acc(rng), acc(rng));
      const FlatState<double> s = forward<double>(v, a, Vector3d(jerk(rng), 0, jerk(rng)), cfg);
      const Vector3d ap = a - Vector3d(0, 0, cfg.gravity_mps2);
      if ((ap - ap.dot(s.x_s) * s.x_s).norm() < cfg.lateral_blend_acc_mps2) continue;
      const Vector3d vb = s.R_b.transpose() * v;
      const double V = vb.norm();
      const double alpha_b = std::atan2(vb.z(), vb.x());  // definition eq. def-alpha
      EXPECT_NEAR(std::remainder(alpha_b - s.alpha_rad, 2 * kPi), 0.0, 1e-9) << i;
      EXPECT_NEAR(vb.y(), 0.0, 1e-9 * V);
      const double c = vb.x() / V, sn = vb.z() / V;
      const Vector3d fa_b =
          Vector3d(phi.phi11 * c + phi.phi13 * sn, 0.0, phi.phi31 * c + phi.phi33 * sn) * V * V;
      const Vector3d ap_model = s.R_b * (Vector3d(s.thrust_acc_mps2, 0, 0) + fa_b);
      EXPECT_LT((ap_model - ap).norm(), 1e-10 * (1.0 + ap.norm())) << i;
    }
  }
  // Level cruise, planner model: a_T balances nothing along x (phi11 = 0), alpha > 0 small.
  const FlatState<double> cruise =
      forward<double>(Vector3d(15, 0, 0), Vector3d::Zero(), Vector3d::Zero(), FlatnessConfig{});
  const double expected_alpha = std::atan2(apflight::kGravity_mps2, 0.0941 * 225.0);
  EXPECT_NEAR(cruise.alpha_rad, expected_alpha, 1e-4);
  EXPECT_NEAR(cruise.thrust_acc_mps2, apflight::kGravity_mps2 * std::sin(expected_alpha), 1e-3);
  EXPECT_GT(cruise.R_b(2, 0), -1.0);
  EXPECT_LT(cruise.R_b(2, 0), 0.0);  // nose above the horizon (NED: negative z component)
}

TEST(Flatness, HoverAtRest) {
  const FlatnessConfig cfg;
  const FlatState<double> s =
      forward<double>(Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(), cfg);
  ASSERT_TRUE(all_finite(s));
  // Facing the hover heading (north), nose up, wing east, belly north.
  EXPECT_LT((s.R_b.col(0) - Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((s.R_b.col(1) - Vector3d(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((s.R_b.col(2) - Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(s.thrust_acc_mps2, apflight::kGravity_mps2, 1e-12);
  EXPECT_NEAR(s.alpha_rad, kPi / 2, 1e-12);
  EXPECT_LT(s.omega_b_radps.norm(), 1e-12);

  // At rest the thrust axis is unit(a_p), a_T = |a_p|, and its tilt rate is exact:
  // d x_b/dt = (I - x_b x_b^T) j / |a_p| = Omega_bz y_b - Omega_by z_b.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> acc(-5.0, 5.0), jerk(-20.0, 20.0);
  for (int i = 0; i < 200; ++i) {
    FlatnessConfig c2 = (i % 2) ? general_config() : FlatnessConfig{};
    c2.hover_heading_rad = acc(rng);
    const Vector3d a(acc(rng), acc(rng), acc(rng));
    const Vector3d j(jerk(rng), jerk(rng), jerk(rng));
    const FlatState<double> r = forward<double>(Vector3d::Zero(), a, j, c2);
    const Vector3d ap = a - Vector3d(0, 0, apflight::kGravity_mps2);
    const Vector3d xb = ap.normalized();
    EXPECT_LT((r.R_b.col(0) - xb).norm(), 1e-12);
    EXPECT_NEAR(r.thrust_acc_mps2, ap.norm(), 1e-12);
    const Vector3d xb_dot = (j - xb.dot(j) * xb) / ap.norm();
    const Vector3d from_rates =
        r.omega_b_radps.z() * r.R_b.col(1) - r.omega_b_radps.y() * r.R_b.col(2);
    EXPECT_LT((from_rates - xb_dot).norm(), 1e-11 * (1.0 + xb_dot.norm())) << i;
    EXPECT_NEAR(r.omega_b_radps.x(), 0.0, 1e-12);  // heading rate at rest is 0 by convention
  }
}

// V from 1 m/s down to 0 and back up along a ray, for several directions and accelerations.
TEST(Flatness, SweepThroughHoverIsFiniteBoundedContinuous) {
  const Vector3d dirs[] = {Vector3d(0, 1, 0), Vector3d(1, 1, -0.5).normalized(),
                           Vector3d(-1, 0.36, 0).normalized(), Vector3d(0, 0, -1),
                           Vector3d(0.1, 0, 1).normalized()};
  const double step = 1e-4;
  for (const FlatnessConfig& cfg : {FlatnessConfig{}, general_config()}) {
    for (const Vector3d& d : dirs) {
      const Vector3d accs[] = {Vector3d::Zero(), 2.0 * d, -2.0 * d, Vector3d(3, -2, 1),
                               Vector3d(0, 0, -4)};
      for (const Vector3d& a : accs) {
        const Vector3d j(1.0, -2.0, 0.5);
        Matrix3d last = Matrix3d::Zero();
        double max_step_deg = 0.0;
        double max_rate = 0.0;
        for (int k = -10000; k <= 10000; ++k) {
          const double V = std::abs(k) * step;
          const auto jac = forward_with_jacobian(V * d, a, j, cfg);
          const FlatState<double>& s = jac.value;
          ASSERT_TRUE(all_finite(s)) << "V=" << V;
          ASSERT_TRUE(jac.d_out_d_vaj.allFinite()) << "V=" << V;
          ASSERT_LT((s.R_b.transpose() * s.R_b - Matrix3d::Identity()).norm(), 1e-12);
          max_rate = std::max(max_rate, s.omega_b_radps.lpNorm<Eigen::Infinity>());
          EXPECT_LT(std::abs(s.thrust_acc_mps2), 30.0);
          if (k > -10000)
            max_step_deg = std::max(max_step_deg, rotation_angle_deg(last.transpose() * s.R_b));
          last = s.R_b;
        }
        // Bounded: with |a| <= 4, |j| <= 2.3 the regularised rates stay moderate.
        EXPECT_LT(max_rate, 40.0) << d.transpose() << " / " << a.transpose();
        // Continuous: no attitude jump between samples 0.1 mm/s apart.
        EXPECT_LT(max_step_deg, 3.0) << d.transpose() << " / " << a.transpose();
      }
    }
  }
}

TEST(Flatness, NoHeapAllocation) {
  const FlatnessConfig cfg = general_config();
  g_eigen_assert_failed = false;
  Eigen::internal::set_is_malloc_allowed(false);
  double sink = 0.0;
  for (const Vector3d& v : {Vector3d(0, 0, 0), Vector3d(0.01, 0, 0), Vector3d(12, 3, -1)}) {
    sink += forward<double>(v, Vector3d(1, 2, 3), Vector3d(-1, 0, 2), cfg).thrust_acc_mps2;
    sink += forward_with_jacobian(v, Vector3d(1, 2, 3), Vector3d(-1, 0, 2), cfg).d_out_d_vaj.sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_FALSE(g_eigen_assert_failed) << "Eigen allocated on the heap (or an Eigen assert fired)";
  // The detector works: a dynamic-size temporary must trip it.
  Eigen::internal::set_is_malloc_allowed(false);
  Eigen::VectorXd dynamic(16);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(g_eigen_assert_failed);
  EXPECT_EQ(dynamic.size(), 16);
}

TEST(Flatness, NonFiniteInputFallsBackToHover) {
  const FlatnessConfig cfg;
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vector3d& bad : {Vector3d(nan, 0, 0), Vector3d(0, inf, 0)}) {
    const FlatState<double> s = forward<double>(bad, Vector3d::Zero(), Vector3d::Zero(), cfg);
    EXPECT_FALSE(s.finite);
    EXPECT_TRUE(all_finite(s));
    EXPECT_NEAR(s.thrust_acc_mps2, apflight::kGravity_mps2, 1e-12);
    const auto jac = forward_with_jacobian(Vector3d::Zero(), bad, Vector3d::Zero(), cfg);
    EXPECT_FALSE(jac.value.finite);
    EXPECT_TRUE(jac.d_out_d_vaj.allFinite());
  }
}

// ---- consistency: integrate Omega_B along a flown helix and compare with R_B(t) -------------

// One lap of a climbing helix (radius 25 m, path angle ~2.3 deg). Path parameter s (metres of
// horizontal arc): accelerates from rest to 12 m/s with sdot = Vm (1 - (1 - x)^4), holds, and
// decelerates with sdot = Vm (1 - x^4): sdot is C3 at the joints, so p is C4 (snap continuous).
struct HelixFlight {
  double radius_m = 25.0;
  double climb_per_m = 0.04;  // dz/ds (NED: z decreases)
  double accel_s = 6.0, decel_s = 6.0, hold_s = 0.0;
  double vmax_param = 0.0;  // sdot in cruise

  HelixFlight() {
    vmax_param = 12.0 / std::sqrt(1.0 + climb_per_m * climb_per_m);
    const double lap = 2 * kPi * radius_m;
    hold_s = (lap - 0.8 * vmax_param * (accel_s + decel_s)) / vmax_param;
  }
  double duration() const { return accel_s + hold_s + decel_s; }

  // Path parameter and its first three time derivatives.
  void profile(double t, double& s, double& sd, double& sdd, double& sddd) const {
    const double vm = vmax_param;
    const double s_acc = 0.8 * vm * accel_s;
    if (t < accel_s) {
      const double x = t / accel_s, u = 1.0 - x;
      s = vm * accel_s * (x - (1.0 - std::pow(u, 5)) / 5.0);
      sd = vm * (1.0 - std::pow(u, 4));
      sdd = 4.0 * vm * std::pow(u, 3) / accel_s;
      sddd = -12.0 * vm * u * u / (accel_s * accel_s);
    } else if (t < accel_s + hold_s) {
      s = s_acc + vm * (t - accel_s);
      sd = vm;
      sdd = sddd = 0.0;
    } else {
      const double x = std::min((t - accel_s - hold_s) / decel_s, 1.0);
      s = s_acc + vm * hold_s + vm * decel_s * (x - std::pow(x, 5) / 5.0);
      sd = vm * (1.0 - std::pow(x, 4));
      sdd = -4.0 * vm * std::pow(x, 3) / decel_s;
      sddd = -12.0 * vm * x * x / (decel_s * decel_s);
    }
  }

  void derivatives(double t, Vector3d& v, Vector3d& a, Vector3d& j) const {
    double s, sd, sdd, sddd;
    profile(t, s, sd, sdd, sddd);
    const double th = s / radius_m, R = radius_m;
    const Vector3d p1(-std::sin(th), std::cos(th), -climb_per_m);
    const Vector3d p2 = Vector3d(-std::cos(th), -std::sin(th), 0.0) / R;
    const Vector3d p3 = Vector3d(std::sin(th), -std::cos(th), 0.0) / (R * R);
    v = sd * p1;
    a = sdd * p1 + sd * sd * p2;
    j = sddd * p1 + 3.0 * sd * sdd * p2 + sd * sd * sd * p3;
  }
};

Eigen::Quaterniond rate_to_qdot(const Eigen::Quaterniond& q, const Vector3d& w) {
  const Eigen::Quaterniond d = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
  return Eigen::Quaterniond(0.5 * d.w(), 0.5 * d.x(), 0.5 * d.y(), 0.5 * d.z());
}

Eigen::Quaterniond add(const Eigen::Quaterniond& q, const Eigen::Quaterniond& d, double h) {
  return Eigen::Quaterniond(q.w() + h * d.w(), q.x() + h * d.x(), q.y() + h * d.y(),
                            q.z() + h * d.z());
}

// RK4 of dq/dt = q (0, Omega_B)/2 from t0 to t1, Omega_B from the map. Returns max attitude
// error vs R_B(t) (deg); `max_rate` gets the largest |Omega_B|.
double integrate_and_compare(const HelixFlight& f, const FlatnessConfig& cfg, double t0, double t1,
                             double dt, double& max_rate) {
  auto omega = [&](double t) {
    Vector3d v, a, j;
    f.derivatives(t, v, a, j);
    return forward<double>(v, a, j, cfg).omega_b_radps;
  };
  auto attitude = [&](double t) {
    Vector3d v, a, j;
    f.derivatives(t, v, a, j);
    return Matrix3d(forward<double>(v, a, j, cfg).R_b);
  };
  Eigen::Quaterniond q(attitude(t0));
  double worst = 0.0;
  max_rate = 0.0;
  const int n = static_cast<int>(std::ceil((t1 - t0) / dt));
  const double h = (t1 - t0) / n;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * h;
    const Vector3d w1 = omega(t), w2 = omega(t + h / 2), w3 = omega(t + h);
    max_rate = std::max(max_rate, w1.norm());
    const Eigen::Quaterniond k1 = rate_to_qdot(q, w1);
    const Eigen::Quaterniond k2 = rate_to_qdot(add(q, k1, h / 2), w2);
    const Eigen::Quaterniond k3 = rate_to_qdot(add(q, k2, h / 2), w2);
    const Eigen::Quaterniond k4 = rate_to_qdot(add(q, k3, h), w3);
    q = Eigen::Quaterniond(q.w() + h / 6 * (k1.w() + 2 * k2.w() + 2 * k3.w() + k4.w()),
                           q.x() + h / 6 * (k1.x() + 2 * k2.x() + 2 * k3.x() + k4.x()),
                           q.y() + h / 6 * (k1.y() + 2 * k2.y() + 2 * k3.y() + k4.y()),
                           q.z() + h / 6 * (k1.z() + 2 * k2.z() + 2 * k3.z() + k4.z()));
    q.normalize();
    worst = std::max(worst, rotation_angle_deg(q.toRotationMatrix().transpose() * attitude(t + h)));
  }
  return worst;
}

TEST(Flatness, IntegratedBodyRatesReproduceAttitudeAlongHelix) {
  const HelixFlight flight;
  ASSERT_GT(flight.hold_s, 1.0);
  for (const FlatnessConfig& base : {FlatnessConfig{}, general_config()}) {
    FlatnessConfig cfg = base;
    cfg.hover_heading_rad = kPi / 2;  // the helix leaves and returns heading east
    double max_rate = 0.0;
    const double err = integrate_and_compare(flight, cfg, 0.0, flight.duration(), 2e-3, max_rate);
    EXPECT_LE(err, 0.5) << "whole flight, rest to rest";
    EXPECT_GT(max_rate, 0.3);  // the test is not vacuous: the vehicle really rotates
    RecordProperty(
        base.phi.phi11 == 0.0 ? "helix_err_deg_planner_phi" : "helix_err_deg_general_phi",
        ::testing::PrintToString(err));
  }
}

TEST(Flatness, HoverHeadingOnlyAffectsTheRestPhase) {
  // With a hover heading 90 deg off the direction of departure the heading at rest is a
  // convention (it swings to the velocity direction below direction_blend_speed_mps, a swing
  // Omega_B does not contain). Once moving, the rates integrate to R_B exactly as before.
  const HelixFlight flight;
  FlatnessConfig cfg;
  cfg.hover_heading_rad = 0.0;
  // Times at which the speed first exceeds / last exceeds 0.1 m/s (sdot(0) = 0, sddot(0) = 8).
  double t_start = 0.0, t_end = flight.duration();
  for (double t = 0.0; t < flight.duration(); t += 1e-4) {
    Vector3d v, a, j;
    flight.derivatives(t, v, a, j);
    if (v.norm() > 0.1) {
      t_start = t;
      break;
    }
  }
  for (double t = flight.duration(); t > 0.0; t -= 1e-4) {
    Vector3d v, a, j;
    flight.derivatives(t, v, a, j);
    if (v.norm() > 0.1) {
      t_end = t;
      break;
    }
  }
  ASSERT_LT(t_start, 0.05);
  ASSERT_GT(t_end, flight.duration() - 0.05);
  double max_rate = 0.0;
  EXPECT_LE(integrate_and_compare(flight, cfg, t_start, t_end, 2e-3, max_rate), 0.5);
  // And the yaw at exact rest is the configured heading, not the departure direction.
  Vector3d v, a, j;
  flight.derivatives(0.0, v, a, j);
  const FlatState<double> rest = forward<double>(v, a, j, cfg);
  EXPECT_NEAR(rest.y_s.dot(Vector3d(1, 0, 0)), 0.0, 1e-12);  // wing perpendicular to north
  EXPECT_GT(rest.y_s.dot(Vector3d(0, 1, 0)), 0.5);
  EXPECT_LT((rest.R_b.col(0) - (a - Vector3d(0, 0, apflight::kGravity_mps2)).normalized()).norm(),
            1e-12);
}

}  // namespace
