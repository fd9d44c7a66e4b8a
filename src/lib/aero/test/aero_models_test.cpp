// SPDX-License-Identifier: BSD-3-Clause
// The three airframe models against the reference table of the data README, hand
// computations, an independent straightforward implementation of the lyu regressors, sign and
// symmetry properties, and robustness at V = 0 / tiny / huge / non-finite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "aero/air_angles.hpp"
#include "aero/airframe_loader.hpp"

namespace {

namespace aero = apflight::aero;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

struct Models {
  std::unique_ptr<aero::PhiTheoryModel> phi;
  std::unique_ptr<aero::MaBsplineModel> ma;
  std::unique_ptr<aero::LyuGlobalModel> lyu;
};

const Models& models() {
  static const Models m = [] {
    Models out;
    const auto dir = aero::default_airframe_dir();
    std::string error;
    out.phi = aero::load_phi_theory(dir / "phi_theory.yaml", &error);
    EXPECT_TRUE(out.phi) << error;
    out.ma = aero::load_ma_bspline(dir / "ma_bspline.yaml", &error);
    EXPECT_TRUE(out.ma) << error;
    out.lyu = aero::load_lyu_global(dir / "lyu_global.json", &error);
    EXPECT_TRUE(out.lyu) << error;
    return out;
  }();
  return m;
}

class AeroModels : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(models().phi && models().ma && models().lyu) << aero::default_airframe_dir();
  }
  const aero::PhiTheoryModel& phi() const { return *models().phi; }
  const aero::MaBsplineModel& ma() const { return *models().ma; }
  const aero::LyuGlobalModel& lyu() const { return *models().lyu; }
  std::vector<const aero::AeroModel*> all() const { return {&phi(), &ma(), &lyu()}; }
};

// ---- Reference table (the aerodynamic data set's README), beta = 0, c = F_B / V^2
// -----------------
struct TableRow {
  double alpha_deg, phi_cx, phi_cz, ma_cx, ma_cz, lyu_cx, lyu_cz, lyu_cl, lyu_cd;
};
constexpr TableRow kTable[] = {
    {0, -0.0288, 0.0000, 0.0062, -0.0494, -0.0165, -0.0002, 0.000, 0.028},
    {10, -0.0284, -0.0500, -0.0077, -0.1312, -0.0010, -0.1084, 0.180, 0.033},
    {20, -0.0271, -0.0985, 0.0027, -0.1421, 0.0054, -0.1469, 0.236, 0.076},
    {60, -0.0144, -0.2495, 0.0015, -0.1943, 0.0239, -0.1651, 0.174, 0.221},
    {90, 0.0000, -0.2881, -0.0189, -0.2122, 0.0117, -0.1788, 0.020, 0.302},
    {-30, -0.0250, 0.1441, 0.0142, 0.1015, -0.0135, 0.1458, -0.202, 0.143},
};
// Half a unit of the printed digit (+ a hair for the binary representation).
constexpr double kTol4 = 0.5e-4 + 1e-12;
constexpr double kTol3 = 0.5e-3 + 1e-12;

TEST_F(AeroModels, MatchReferenceTable) {
  constexpr double kV = 10.0;
  for (const TableRow& row : kTable) {
    const double a = row.alpha_deg * kDeg;
    const Vector3d c_phi = aero::wrench_at(phi(), kV, a, 0.0).force_b_n / (kV * kV);
    const Vector3d c_ma = aero::wrench_at(ma(), kV, a, 0.0).force_b_n / (kV * kV);
    const Vector3d c_lyu = aero::wrench_at(lyu(), kV, a, 0.0).force_b_n / (kV * kV);
    const aero::LyuCoefficients k = lyu().coefficients(a, 0.0);
    SCOPED_TRACE("alpha = " + std::to_string(row.alpha_deg) + " deg");
    EXPECT_NEAR(c_phi.x(), row.phi_cx, kTol4);
    EXPECT_NEAR(c_phi.z(), row.phi_cz, kTol4);
    EXPECT_NEAR(c_ma.x(), row.ma_cx, kTol4);
    EXPECT_NEAR(c_ma.z(), row.ma_cz, kTol4);
    EXPECT_NEAR(c_lyu.x(), row.lyu_cx, kTol4);
    EXPECT_NEAR(c_lyu.z(), row.lyu_cz, kTol4);
    EXPECT_NEAR(k.lift, row.lyu_cl, kTol3);
    EXPECT_NEAR(k.drag, row.lyu_cd, kTol3);
    // No side force at beta = 0 for phi and ma. lyu's CY keeps its beta-even B1/B3 blocks
    // (cb^2 = 1 at beta = 0), so F_By = q CY(alpha, 0) there, small but not zero.
    EXPECT_NEAR(c_phi.y(), 0.0, 1e-15);
    EXPECT_NEAR(c_ma.y(), 0.0, 1e-15);
    EXPECT_NEAR(c_lyu.y(), 0.5 * lyu().rho_kg_per_m3() * k.side, 1e-15);
  }
}

// ---- Hand computations ----------------------------------------------------------------------

TEST_F(AeroModels, PhiTheoryHandValues) {
  // alpha = 30 deg, beta = 20 deg, V = 10: v_B = 10 [cos30 cos20, sin20, sin30 cos20]
  //   = [8.137977, 3.420201, 4.698463], |v_B| = 10, Phi = diag(-0.0288102, 0, -0.2881019):
  // F_x = -0.028810194682436067 * 100 * 0.8660254 * 0.9396926 = -2.3445670
  // F_y = 0 (phi_22 = 0)
  // F_z = -0.28810194682436063 * 100 * 0.5 * 0.9396926 = -13.5363637
  const aero::AeroWrench w = aero::wrench_at(phi(), 10.0, 30 * kDeg, 20 * kDeg);
  EXPECT_NEAR(w.force_b_n.x(), -2.3445669631790533, 1e-9);
  EXPECT_NEAR(w.force_b_n.y(), 0.0, 1e-15);
  EXPECT_NEAR(w.force_b_n.z(), -13.536363673245292, 1e-9);
  EXPECT_EQ(w.moment_b_nm, Vector3d::Zero());
}

TEST_F(AeroModels, MaBsplineHandValueAtZeroAlpha) {
  // alpha = 0 is the simple knot t_12 of both knot vectors (degrees): cx: t_10..t_14 =
  // -20, -5, 0, 10, 20; cz: -20, -5, 0, 10, 12. Cox-de Boor at x = t_12 (span 12):
  //   N_{11,1} = 1;  N_{10,2} = (10-0)/(10+5) = 2/3,  N_{11,2} = 5/15 = 1/3;
  //   N_{9,3} = 10/30 * 2/3 = 2/9;  N_{12,3} = 0;
  //   cx: N_{10,3} = 20/30 * 2/3 + 20/25 * 1/3 = 32/45,  N_{11,3} = 5/25 * 1/3 = 1/15;
  //   cz: N_{10,3} = 20/30 * 2/3 + 12/17 * 1/3 = 104/153, N_{11,3} = 5/17 * 1/3 = 5/51.
  // Cx(0) = 0.0073405183 * 2/9 + 0.0721222864 * 32/45 - 0.1215874600 / 15 = 0.0448123549
  // Cz(0) = 0.3534624364 * 2/9 - 0.5267124994 * 104/153 - 0.8121011770 * 5/51 = -0.3590973513
  // times scale_factor 0.1376622506: cx = 0.0061689696, cz = -0.0494341496 (table: 0.0062,
  // -0.0494).
  EXPECT_NEAR(ma().cx(0.0), 0.04481235487137467, 1e-12);
  EXPECT_NEAR(ma().cz(0.0), -0.3590973513203485, 1e-12);
  const Vector3d f = aero::wrench_at(ma(), 1.0, 0.0, 0.0).force_b_n;
  EXPECT_NEAR(f.x(), 0.006168969627700684, 1e-12);
  EXPECT_NEAR(f.z(), -0.04943414957864802, 1e-12);
  // Clamped ends interpolate the end coefficients: Cx(-pi) = -0.09209392976802744,
  // Cz(-pi) = 0.31795166477670894, Cx(pi) = -0.08832104326527565, Cz(pi) = 0.2655845197412601.
  EXPECT_NEAR(ma().cx(-kPi), -0.09209392976802744, 1e-12);
  EXPECT_NEAR(ma().cz(-kPi), 0.31795166477670894, 1e-12);
  EXPECT_NEAR(ma().cx(kPi), -0.08832104326527565, 1e-12);
  EXPECT_NEAR(ma().cz(kPi), 0.2655845197412601, 1e-12);
  // beta enters only as cos(beta): 30 deg sideslip scales the force by 0.8660254.
  const Vector3d fb = aero::wrench_at(ma(), 1.0, 0.0, 30 * kDeg).force_b_n;
  EXPECT_NEAR(fb.x(), 0.006168969627700684 * std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR(fb.y(), 0.0, 1e-15);
}

TEST_F(AeroModels, LyuHandValuesAtZeroAlpha) {
  // alpha = beta = 0: sa = 0, ca = cb = 1, sb = 0, so B = [1, 0], B1 = [1, pi], B3 = [1, -pi],
  // N_L = e_1 (only cb^2 ca^3 = 1), N_M = e_1 (cb^2 ca^2 = 1), N_Y = 0.
  // Windows w(0) = 1 - 1/(1 + exp(-k1 a1)) - 1/(1 + exp(k2 a2)):
  //   w(-190,1,-170,1) = 0.0139143, w(-170,1,-20,0.5) = 0.4075408, w(-11,20,18,10) = 0.9375291,
  //   w(18,10,170,1) = -0.0075126, w(170,1,190,1) = 0.0139143, w(-170,1,-10,0.5) = 0.4292608.
  // CL = 0.0139143 (-2.8465 + 23.1516 pi) + 0.4075408 (-0.7335) + 0.9375291 (0.0031)
  //      - 0.0075126 (-0.1286) + 0.0139143 (-4.3496 - 14.1041 pi)
  //    = 0.9724186 - 0.2989312 + 0.0029063 + 0.0009661 - 0.6770539 = 0.0003060
  // CD = 0.0139143 (-0.5908 - 1.8161 pi) + 0.4292608 (-0.2045) + 0.9375291 (-0.0032)
  //      - 0.0075126 (0.1533) + 0.0139143 (0.7917 + 4.4927 pi)
  //    = -0.0876077 - 0.0877838 - 0.0030001 - 0.0011517 + 0.2074053 = 0.0278619
  // Cm = 0.0139143 (-1.9963 - 2.5059 pi) + 0.4075408 (0.5987) + 0.9375291 (-0.0798)
  //      - 0.0075126 (-0.1059) + 0.0139143 (-0.5789 - 0.7902 pi)
  //    = -0.1373174 + 0.2439947 - 0.0748148 + 0.0007956 - 0.0425970 = -0.0099390
  const aero::LyuCoefficients c = lyu().coefficients(0.0, 0.0);
  EXPECT_NEAR(c.lift, 0.0003059923756023597, 1e-12);
  EXPECT_NEAR(c.drag, 0.027861947309860857, 1e-12);
  EXPECT_NEAR(c.pitch, -0.009938978773170765, 1e-12);
  // F_B = q [-CD, CY, -CL] at alpha = 0, q = 0.5 * 1.185 * 100 = 59.25; M_B = q [0, Cm, 0].
  const aero::AeroWrench w = aero::wrench_at(lyu(), 10.0, 0.0, 0.0);
  EXPECT_NEAR(w.force_b_n.x(), -59.25 * 0.027861947309860857, 1e-10);
  EXPECT_NEAR(w.force_b_n.z(), -59.25 * 0.0003059923756023597, 1e-10);
  EXPECT_NEAR(w.moment_b_nm.y(), 59.25 * -0.009938978773170765, 1e-10);
  EXPECT_EQ(w.moment_b_nm.x(), 0.0);
  EXPECT_EQ(w.moment_b_nm.z(), 0.0);
}

// ---- Independent straightforward implementation of the lyu regressors (README, literally) ---

double window(double a, double a1_deg, double k1, double a2_deg, double k2) {
  return 1.0 - 1.0 / (1.0 + std::exp(k1 * (a - a1_deg * kDeg))) -
         1.0 / (1.0 + std::exp(-k2 * (a - a2_deg * kDeg)));
}

std::vector<double> reference_regressor(int which, double a, double b) {
  const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
  const double asb = std::abs(sb), sgn2 = b * std::abs(b);
  const std::vector<double> B = {cb * cb, a * cb * cb};
  const std::vector<double> B1 = {cb * cb, (a + kPi) * cb * cb};
  const std::vector<double> B3 = {cb * cb, (a - kPi) * cb * cb};
  const std::vector<double> NL = {
      cb * cb * ca * ca * ca, ca * sb * sb,       ca * cb * cb * sa * sa,
      sa * ca * ca * cb * cb, sa * sb * sb,       sa * sa * sa * cb * cb,
      asb * cb * ca * ca,     sa * ca * cb * asb, asb * cb * sa * sa};
  const std::vector<double> NY = {sgn2 * sb * sb, sb * cb * ca, sb * cb * sa};
  const std::vector<double> NM = {cb * cb * ca * ca, sb * sb,           cb * cb * sa * sa,
                                  asb * cb * ca,     sa * ca * cb * cb, asb * cb * sa};
  std::vector<double> r;
  auto add = [&](const std::vector<double>& block, double w) {
    for (double x : block) r.push_back(w * x);
  };
  const double w_lo = window(a, -190, 1, -170, 1), w_hi = window(a, 170, 1, 190, 1);
  const double w_pre = window(a, -11, 20, 18, 10);
  switch (which) {
    case 0:  // CL
    case 1:  // CD
      add(B1, w_lo);
      add(NL, which == 0 ? window(a, -170, 1, -20, 0.5) : window(a, -170, 1, -10, 0.5));
      add(B, w_pre);
      add(NL, window(a, 18, 10, 170, 1));
      add(B3, w_hi);
      break;
    case 2:  // CY
      add(B1, w_lo);
      add(NY, window(a, -170, 1, -90, 1));
      add(NY, window(a, -90, 1, -11, 1));
      add(NY, window(a, 20, 1, 170, 1));
      add(B3, w_hi);
      break;
    case 3:  // Cl
      add(B1, w_lo);
      add(NY, window(a, -170, 1, -90, 5));
      add(NY, window(a, -90, 5, -20, 0.5));
      add(B, w_pre);
      add(NY, window(a, 90, 5, 170, 1));
      add(NY, window(a, 18, 10, 90, 5));
      add(B3, w_hi);
      break;
    case 4:  // Cm
      add(B1, w_lo);
      add(NM, window(a, -170, 1, -20, 0.5));
      add(B, w_pre);
      add(NM, window(a, 18, 10, 170, 1));
      add(B3, w_hi);
      break;
    default:  // Cn
      add(B1, w_lo);
      add(NY, window(a, -170, 1, -10, 10));
      add(B, window(a, -10, 10, 18, 10));
      add(NY, window(a, 0, 0.5, 170, 1));
      add(B3, w_hi);
      break;
  }
  return r;
}

// The file's vectors, parsed independently of the loader.
const std::vector<std::vector<double>>& file_vectors() {
  static const std::vector<std::vector<double>> k = {
      {-2.8465, 23.1516, -0.7335, 0.1407, 0.093,  3.8276,  -0.0006, 3.1951,
       -0.0289, 0.6425,  0.0164,  0.0031, 0.6174, -0.1286, 0.0342,  -0.5109,
       0.0982,  -0.0006, 0.1985,  -0.007, 0.041,  0.0037,  -4.3496, 14.1041},
      {-0.5908, -1.8161, -0.2045, -0.0036, -0.2861, -0.8862, -0.059,  -0.9215,
       0.013,   -0.0035, 0.4958,  -0.0032, 0.0762,  0.1533,  -0.0009, 0.1891,
       0.0159,  0.0172,  0.251,   0.0032,  -0.1227, 0.174,   0.7917,  -4.4927},
      {-0.0678, 0.1151, -0.1024, 0.6002, 0.5367, -0.0922, -0.8523, -0.522, -0.1006, 0.2266, -0.0345,
       -0.0768, 0.0748},
      {-0.024, 0.0172, -0.0219, -0.0085, -0.2163, -0.0143, -0.0152, -0.1874, -0.0021, -0.0065,
       -0.011, 0.0029, -0.0184, -0.0028, 0.0203, -0.0158, -0.0245, -0.0068},
      {-1.9963, -2.5059, 0.5987, 0.012, 0.7977, 0.0543, 0.631, -0.1122, -0.0798, -0.2177, -0.1059,
       0.0029, -0.1388, 0.0132, -0.2605, 0.0015, -0.5789, 0.7902},
      {0.0681, -0.0338, 0.0054, 0.0028, -0.0052, 0.0034, -0.0048, 0.0217, 0.0111, 0.0121, 0.0685,
       0.024}};
  return k;
}

double reference_coefficient(int which, double a, double b) {
  const std::vector<double> r = reference_regressor(which, a, b);
  const std::vector<double>& k = file_vectors()[static_cast<std::size_t>(which)];
  EXPECT_EQ(r.size(), k.size());
  double s = 0.0;
  for (std::size_t i = 0; i < r.size() && i < k.size(); ++i) s += k[i] * r[i];
  return s;
}

TEST_F(AeroModels, LyuMatchesStraightforwardImplementationEverywhere) {
  aero::LyuGlobalOptions options;
  options.roll_yaw_moments = true;
  std::string error;
  const auto full =
      aero::load_lyu_global(aero::default_airframe_dir() / "lyu_global.json", &error, options);
  ASSERT_TRUE(full) << error;
  for (int deg = -180; deg <= 180; deg += 2) {
    const double a = deg * kDeg;
    for (double b : {-80.0, -30.0, -5.0, 0.0, 3.0, 25.0, 89.0}) {
      const double beta = b * kDeg;
      const aero::LyuCoefficients c = lyu().coefficients(a, beta);
      const double got[6] = {c.lift, c.drag, c.side, c.roll, c.pitch, c.yaw};
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(got[i], reference_coefficient(i, a, beta), 1e-12)
            << "coefficient " << i << " alpha " << a / kDeg << " beta " << b;
      }
      // Wrench: F_B = q R_y(alpha) [-CD, CY, -CL], M_B = q [Cl, Cm, Cn] (all three kept here).
      const double v = 12.0, q = 0.5 * 1.185 * v * v;
      const aero::AeroWrench w = aero::wrench_at(*full, v, a, beta);
      const double sa = std::sin(a), ca = std::cos(a);
      const Vector3d f_expect(q * (-c.drag * ca + c.lift * sa), q * c.side,
                              q * (-c.drag * sa - c.lift * ca));
      EXPECT_LT((w.force_b_n - f_expect).norm(), 1e-9 * (1.0 + f_expect.norm()));
      EXPECT_LT((w.moment_b_nm - q * Vector3d(c.roll, c.pitch, c.yaw)).norm(), 1e-9);
    }
  }
}

// ---- Signs and symmetries -------------------------------------------------------------------

TEST_F(AeroModels, SmallPositiveAlphaGivesLiftTowardMinusZ) {
  for (const aero::AeroModel* m : all()) {
    for (double deg : {1.0, 3.0, 5.0, 8.0, 12.0}) {
      EXPECT_LT(aero::wrench_at(*m, 15.0, deg * kDeg, 0.0).force_b_n.z(), 0.0)
          << m->name() << " alpha " << deg;
      EXPECT_LT(aero::wrench_at(*m, 15.0, deg * kDeg, 10 * kDeg).force_b_n.z(), 0.0)
          << m->name() << " alpha " << deg << " beta 10";
    }
  }
}

TEST_F(AeroModels, PhiTheoryQuadraticInVelocityAndOddInAlpha) {
  for (double a = -3.0; a <= 3.0; a += 0.25) {
    const Vector3d f = aero::wrench_at(phi(), 8.0, a, 0.0).force_b_n;
    const Vector3d g = aero::wrench_at(phi(), 8.0, -a, 0.0).force_b_n;
    EXPECT_NEAR(f.x(), g.x(), 1e-12);   // cos(alpha) shaped
    EXPECT_NEAR(f.z(), -g.z(), 1e-12);  // sin(alpha) shaped
    // F(-v) = -F(v), F(2v) = 4F(v).
    const Vector3d v = aero::air_velocity_b(8.0, a, 0.2);
    EXPECT_LT((phi().wrench(-v).force_b_n + phi().wrench(v).force_b_n).norm(), 1e-12);
    EXPECT_LT((phi().wrench(2 * v).force_b_n - 4 * phi().wrench(v).force_b_n).norm(), 1e-11);
  }
}

TEST_F(AeroModels, SideslipSymmetry) {
  double max_odd_side = 0.0;
  for (int deg = -180; deg <= 180; deg += 7) {
    const double a = deg * kDeg;
    for (double b : {5.0, 20.0, 60.0}) {
      const double beta = b * kDeg;
      // phi, ma: force even in beta (ma through cos(beta); phi's F_y = phi_22 v_y |v| = 0).
      for (const aero::AeroModel* m : {static_cast<const aero::AeroModel*>(&phi()),
                                       static_cast<const aero::AeroModel*>(&ma())}) {
        const Vector3d fp = aero::wrench_at(*m, 9.0, a, beta).force_b_n;
        const Vector3d fm = aero::wrench_at(*m, 9.0, a, -beta).force_b_n;
        EXPECT_LT((fp - fm).norm(), 1e-12) << m->name();
        EXPECT_NEAR(fp.y(), 0.0, 1e-12);
      }
      // lyu: CL, CD, Cm even in beta (only cb, sb^2, |sb| appear); CY, Cl, Cn are odd N_Y
      // terms plus the beta-even cb^2 blocks, so C(b) + C(-b) = 2 cb^2 C(beta = 0).
      const aero::LyuCoefficients p = lyu().coefficients(a, beta);
      const aero::LyuCoefficients m = lyu().coefficients(a, -beta);
      const aero::LyuCoefficients z = lyu().coefficients(a, 0.0);
      const double cb2 = std::cos(beta) * std::cos(beta);
      EXPECT_NEAR(p.lift, m.lift, 1e-13);
      EXPECT_NEAR(p.drag, m.drag, 1e-13);
      EXPECT_NEAR(p.pitch, m.pitch, 1e-13);
      EXPECT_NEAR(p.side + m.side, 2 * cb2 * z.side, 1e-13);
      EXPECT_NEAR(p.roll + m.roll, 2 * cb2 * z.roll, 1e-13);
      EXPECT_NEAR(p.yaw + m.yaw, 2 * cb2 * z.yaw, 1e-13);
      max_odd_side = std::max(max_odd_side, std::abs(p.side - m.side));
    }
  }
  EXPECT_GT(max_odd_side, 0.1);  // the odd sideslip terms are really there
}

// ---- Robustness ------------------------------------------------------------------------------

TEST_F(AeroModels, FiniteEverywhereAndZeroAtRest) {
  for (const aero::AeroModel* m : all()) {
    SCOPED_TRACE(m->name());
    const aero::AeroWrench rest = m->wrench(Vector3d::Zero());
    EXPECT_EQ(rest.force_b_n, Vector3d::Zero());
    EXPECT_EQ(rest.moment_b_nm, Vector3d::Zero());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const Vector3d& bad : {Vector3d(nan, 1, 1), Vector3d(1, inf, 1), Vector3d(1, 1, -inf)}) {
      const aero::AeroWrench w = m->wrench(bad);
      EXPECT_EQ(w.force_b_n, Vector3d::Zero());
      EXPECT_EQ(w.moment_b_nm, Vector3d::Zero());
    }
    for (double speed : {1e-300, 1e-12, 0.3, 0.4999, 0.5, 0.5001, 1.0, 30.0, 999.0, 1e6, 1e300}) {
      for (double a = -kPi; a <= kPi; a += 15.0 * kDeg) {
        for (double b = -90.0; b <= 90.0; b += 22.5) {
          const aero::AeroWrench w = aero::wrench_at(*m, speed, a, b * kDeg);
          EXPECT_TRUE(w.force_b_n.allFinite() && w.moment_b_nm.allFinite())
              << "V " << speed << " alpha " << a << " beta " << b;
        }
      }
    }
    // Below 0.5 m/s the angles are 0: the force scales with V^2 at fixed (alpha, beta) = 0.
    if (m != &phi()) {
      const Vector3d f1 = m->wrench(Vector3d(0, 0.2, 0)).force_b_n;
      const Vector3d f2 = aero::wrench_at(*m, 0.2, 0.0, 0.0).force_b_n;
      EXPECT_LT((f1 - f2).norm(), 1e-15);
    }
    // Saturation: 1e6 m/s gives the wrench at kMaxAirspeedMps in the same direction.
    const Vector3d dir = aero::air_velocity_b(1.0, 0.3, 0.1);
    const aero::AeroWrench huge = m->wrench(1e6 * dir);
    const aero::AeroWrench at_max = m->wrench(aero::kMaxAirspeedMps * dir);
    EXPECT_LT((huge.force_b_n - at_max.force_b_n).norm(), 1e-9 * at_max.force_b_n.norm());
  }
}

TEST_F(AeroModels, LyuCoefficientsWrapAndSanitiseAngles) {
  const aero::LyuCoefficients c = lyu().coefficients(0.4, 0.2);
  const aero::LyuCoefficients wrapped = lyu().coefficients(0.4 + 2 * kPi, 0.2);
  EXPECT_NEAR(c.lift, wrapped.lift, 1e-12);
  EXPECT_NEAR(c.pitch, wrapped.pitch, 1e-12);
  const aero::LyuCoefficients nan = lyu().coefficients(std::nan(""), std::nan(""));
  const aero::LyuCoefficients zero = lyu().coefficients(0.0, 0.0);
  EXPECT_EQ(nan.lift, zero.lift);
  EXPECT_EQ(nan.drag, zero.drag);
}

}  // namespace
