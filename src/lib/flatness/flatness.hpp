// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Coordinated-flight differential-flatness map D_F of a tail-sitter with the phi-theory
// aerodynamic model (paper Sec. III-A, eqs. stablity-frame-df ... omega-b). Flat output: the
// position p; the map takes (v, a, j) = p^(1:3) and returns the stability frame S, the attitude
// R_B, the thrust acceleration a_T and the body rates Omega_B.
//
// Frames: world NED (gravity g = (0, 0, +g0)), proper acceleration a_p = a - g (points up in
// hover). S: x_s = v / V, z_s = -unit((I - x_s x_s^T) a_p), y_s = z_s x x_s. B is S rotated
// about y_s: R_B = R_S * SR_B(alpha), SR_B = [[c,0,s],[0,1,0],[-s,0,c]], so
// x_b = c x_s - s z_s, y_b = y_s, z_b = s x_s + c z_s, and v_B = V (c, 0, s).
//
// phi model (frame B, mass-normalised): f_a / m = [[phi11, phi13], [phi31, phi33]] (c, s) V^2 in
// the x_b/z_b components, zero side force. From a_p,B = a_T e_x + f_a/m:
//   z_b row: alpha = atan2(N, D),  N = phi31 V^2 - a_p,sz,  D = a_p,sx - phi33 V^2  (paper eq.)
//   x_b row: a_T = (a_p,sx - phi11 V^2) c - (a_p,sz + phi13 V^2) s.
// NOTE: the paper's eq. thrust-acceleration-determination has +phi11, +phi13; that is
// inconsistent with its own eq. phi-model and alpha-requirement (it agrees only when
// phi11 = phi13 = 0, which is the planner's case). The form above is derived from those two
// equations and is verified by the reconstruction test (a_T x_b + f_a/m == a - g).
// alpha-dot is d/dt atan2(N, D) = (D N' - N D') / (N^2 + D^2), which expands to the paper's
// eq. alpha-dot-phi with gamma_1, gamma_2; 2 V dV/dt is evaluated as 2 v.a (exact, smooth at 0).
//
// ---------------------------------------------------------------------------------------------
// Regularisation (the paper's formulas hold only for V > 0 and |(I - x_s x_s^T) a_p| > 0).
// All thresholds are in FlatnessConfig. Every blend uses the C2 cutoff
//   w(x) = 1 - (10 x^3 - 15 x^4 + 6 x^5) on [0, 1], w = 1 for x <= 0, w = 0 for x >= 1,
// so the map is EXACT (the paper's formulas, to round-off; tested to 1e-12) whenever
//   V >= max(direction_blend_speed_mps, rate_reg_speed_mps),
//   |(I - x_s x_s^T) a_p| >= max(lateral_blend_acc_mps2, rate_reg_lateral_acc_mps2), and
//   sqrt(N^2 + D^2) >= alpha_reg_acc_mps2,
// and C2 in (v, a, j) everywhere except the point singularities listed below.
//  1. Forward axis x_s = unit(v + w(V / V_d) V_d h), V_d = direction_blend_speed_mps, h the hover
//     heading (cos psi, sin psi, 0) projected perpendicular to a_p (psi = hover_heading_rad). At
//     rest x_s = h: the vehicle hovers facing psi. For V < V_d the velocity has a small component
//     off x_s (a sideslip at a speed where aerodynamic forces are ~1e-4 of gravity).
//  2. Belly axis z_s = unit(-(I - x_s x_s^T) a_p + w(L / L_d) L_d z_ref), L = |(I - x_s x_s^T)
//  a_p|,
//     L_d = lateral_blend_acc_mps2, z_ref = unit(x_s x r), r = e_z x h the hover right wing
//     (covers vertical climb/descent, where the wing direction is not defined by p). Inside the
//     blend a_p keeps a lateral component <= L_d that S does not represent.
//  3. Divisions, each exact above its scale and bounded below it:
//       1/V     -> V^2 / (V^3 + V_r^3 w(V/V_r))           (V_r = rate_reg_speed_mps; <= 1/V_r,
//                                                         ~V^2/V_r^3 -> 0 at rest, C2 in v)
//       1/a_p,sz -> x / (x^2 + L_r^2 w(|x|/L_r))          (L_r = rate_reg_lateral_acc_mps2)
//       1/(N^2 + D^2) -> 1 / (r^2 + R^2 w(r/R)), r^2 = N^2 + D^2   (R = alpha_reg_acc_mps2)
//     Omega_s,y = -(z_s.a)/V and Omega_s,z = (y_s.g)/V are therefore underestimated below V_r
//     (both are 0 at rest). On a smooth path through rest (v ~ t^n along a fixed direction,
//     curvature kappa) the true values are ~V kappa, so the error is <= V_r kappa; for a
//     manoeuvre that turns the velocity sharply at low speed the true rate ~|a_lat|/V (a yaw
//     about the thrust axis) is capped near |a_lat| / V_r. At rest the thrust-axis rates
//     Omega_b,y and Omega_b,z do not depend on Omega_s,y/z at all (they cancel analytically), so
//     they stay exact: x_b = unit(a_p) and its rate is (I - x_b x_b^T) j / |a_p|. Only the yaw
//     rate about x_b, Omega_b,x, carries the low-speed error. Omega_s,x is regularised only
//     near a_p,sz = 0 (near-vertical flight or free fall).
//  4. Omega_B is computed from the (regularised) formulas, not by differentiating the
//     regularised R_B: the hover heading chosen at rest is a convention, and the yaw swing from
//     h to the direction of motion inside V < V_d does NOT appear in Omega_B (on purpose: the
//     heading at rest is free and the planner must not be penalised for it). In the exact region
//     Omega_B equals R_B^T dR_B/dt along any trajectory; between V_d and V_r they differ by the
//     item-3 error (integrating Omega_B along a rest-to-rest 12 m/s helix reproduces R_B(t)
//     to 0.03 deg). Inside V < V_d the split of the (exact) thrust-axis tilt rate between
//     Omega_b,y and Omega_b,z follows the hover heading, so a planner should set
//     hover_heading_rad to the departure/arrival direction of travel.
// Unavoidable point singularities (a continuous unit wing vector cannot extend over the disk
// V < V_d, winding-number argument): v = -w(V/V_d) V_d h (backing into the hover heading at
// V < V_d), a_p (anti)parallel to v with z_ref degenerate, and N = D = 0 (zero thrust in a
// vertical fall at terminal speed). There the code returns a fixed fallback axis: outputs stay
// finite, R_B orthonormal, derivatives finite (large near the point) - never NaN.
// Non-finite input: FlatState::finite = false and the state of hover at rest is returned.
// ---------------------------------------------------------------------------------------------
// Flight-path safe: fixed-size Eigen types, no allocation, no exceptions.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "constants/constants.hpp"

namespace apflight::flatness {

// Mass-normalised phi-theory coefficients, 1/m, frame B (f_a / m = Phi (c, 0, s) V^2).
struct PhiCoefficients {
  double phi11 = 0.0;
  double phi13 = 0.0;
  double phi31 = 0.0;
  double phi33 = -0.0941;
};

// The planner's aerodynamic-prior-free model: only the flat-plate normal force,
// phi33 = -0.5 rho S C_D,flat / m (negative: the normal force opposes the airflow in B).
inline PhiCoefficients planner_phi(double rho_kgpm3 = 1.225, double wing_area_m2 = 0.24,
                                   double cd_flat = 1.28, double mass_kg = 2.0) {
  PhiCoefficients phi;
  phi.phi33 = -0.5 * rho_kgpm3 * wing_area_m2 * cd_flat / mass_kg;
  return phi;
}

struct FlatnessConfig {
  PhiCoefficients phi;
  double gravity_mps2 = kGravity_mps2;
  // Yaw (rad, from north towards east) of the forward axis at rest; see regularisation 1.
  double hover_heading_rad = 0.0;
  // Below this speed x_s blends from v/V to the hover heading (regularisation 1), m/s.
  double direction_blend_speed_mps = 0.05;
  // Below this lateral proper acceleration z_s blends to the hover belly axis (2), m/s^2.
  double lateral_blend_acc_mps2 = 0.05;
  // 1/V regularisation scale in Omega_s,y and Omega_s,z (3), m/s.
  double rate_reg_speed_mps = 0.5;
  // 1/|a_p,sz| regularisation scale in Omega_s,x (3), m/s^2.
  double rate_reg_lateral_acc_mps2 = 0.5;
  // 1/sqrt(N^2 + D^2) regularisation scale in alpha-dot (3), m/s^2.
  double alpha_reg_acc_mps2 = 0.5;
};

// True when every field is finite and every regularisation scale is positive.
inline bool is_valid(const FlatnessConfig& c) {
  const double vals[] = {c.phi.phi11,
                         c.phi.phi13,
                         c.phi.phi31,
                         c.phi.phi33,
                         c.gravity_mps2,
                         c.hover_heading_rad,
                         c.direction_blend_speed_mps,
                         c.lateral_blend_acc_mps2,
                         c.rate_reg_speed_mps,
                         c.rate_reg_lateral_acc_mps2,
                         c.alpha_reg_acc_mps2};
  for (double x : vals) {
    if (!std::isfinite(x)) return false;
  }
  return c.direction_blend_speed_mps > 0.0 && c.lateral_blend_acc_mps2 > 0.0 &&
         c.rate_reg_speed_mps > 0.0 && c.rate_reg_lateral_acc_mps2 > 0.0 &&
         c.alpha_reg_acc_mps2 > 0.0;
}

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

template <class S>
struct FlatState {
  Vec3<S> x_s, y_s, z_s;             // stability-frame axes in world (NED)
  S ap_sx, ap_sz;                    // proper acceleration a_p = a - g in S (y component is 0)
  S ap_dot_sx, ap_dot_sz;            // its derivative, eq. df-ap-S-dot
  Vec3<S> omega_s;                   // stability-frame angular velocity in S, rad/s
  S speed_mps, tangential_acc_mps2;  // V and dV/dt = x_s . a
  S alpha_rad, alpha_dot_radps;      // eq. alpha-cal-phi (atan2 form) and alpha-dot-phi
  Eigen::Matrix<S, 3, 3> R_b;        // body attitude, body->world: R_B = R_S * SR_B
  S thrust_acc_mps2;                 // a_T, eq. thrust-acceleration-determination
  Vec3<S> omega_b_radps;             // body rates, eq. omega-b
  bool finite = true;                // false: non-finite input, hover-at-rest state returned
};

namespace detail {

inline constexpr double kTinySq = 1e-24;  // squared norms below this count as zero

inline double value_of(double x) {
  return x;
}
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& x) {
  return x.value();
}

// C2 cutoff w(x): 1 for x <= 0, 0 for x >= 1, quintic smoothstep complement between.
template <class S>
S cutoff(const S& x) {
  const double xv = value_of(x);
  if (xv <= 0.0) return S(1.0);
  if (xv >= 1.0) return S(0.0);
  return S(1.0) - x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

template <class S>
S abs_s(const S& x) {
  return value_of(x) < 0.0 ? S(-x) : S(x);
}

// Regularised reciprocal: exactly 1/x for |x| >= x1, 0 at x = 0, smooth (C2), |result| <= 2/x1.
template <class S>
S inv_reg(const S& x, double x1) {
  const S w = cutoff(S(abs_s(x) / x1));
  return x / (x * x + (x1 * x1) * w);
}

// Regularised 1/x for a magnitude x >= 0: exactly 1/x for x >= x1, x^2/x1^3 near 0 (so a
// function of |v| stays C2 in v), at most ~1/x1.
template <class S>
S inv_reg_magnitude(const S& x, double x1) {
  const S w = cutoff(S(x / x1));
  return x * x / (x * x * x + (x1 * x1 * x1) * w);
}

// Regularised 1/r^2 from r^2 >= 0: exactly 1/r^2 for r >= r1, at most ~1.6/r1^2.
template <class S>
S inv_sq_reg(const S& r2, const S& r, double r1) {
  return S(1.0) / (r2 + (r1 * r1) * cutoff(S(r / r1)));
}

// |u| with a zero (not NaN) derivative at u = 0.
template <class S>
S safe_norm(const Vec3<S>& u) {
  using std::sqrt;
  const S n2 = u.squaredNorm();
  if (value_of(n2) <= kTinySq) return S(0.0);
  return sqrt(n2);
}

// unit(u), or `fallback` (already unit) when u is (numerically) zero.
template <class S>
Vec3<S> unit_or(const Vec3<S>& u, const Vec3<S>& fallback) {
  using std::sqrt;
  const S n2 = u.squaredNorm();
  if (value_of(n2) <= kTinySq) return fallback;
  return u / sqrt(n2);
}

// atan2 for any scalar type without Eigen's dynamic-size AutoDiff overload (which allocates and
// returns NaN derivatives at the origin): value from std::atan2, first-order terms from the
// exact derivative (D dN - N dD) / (N^2 + D^2); zero derivative at the origin.
template <class S>
S atan2_s(const S& n, const S& d) {
  const double nv = value_of(n);
  const double dv = value_of(d);
  const double r2 = nv * nv + dv * dv;
  const S angle(std::atan2(nv, dv));
  if (r2 <= kTinySq) return angle;
  return angle + (dv * (n - nv) - nv * (d - dv)) / r2;
}

template <class S>
Vec3<S> constant_vec(double x, double y, double z) {
  return Vec3<S>(S(x), S(y), S(z));
}

}  // namespace detail

// Hover heading unit vector h and hover right wing r = e_z x h (NED, horizontal).
inline Eigen::Vector3d hover_heading(const FlatnessConfig& cfg) {
  return {std::cos(cfg.hover_heading_rad), std::sin(cfg.hover_heading_rad), 0.0};
}

template <class S>
FlatState<S> forward(const Vec3<S>& v, const Vec3<S>& a, const Vec3<S>& j,
                     const FlatnessConfig& cfg) {
  using detail::constant_vec;
  using detail::cutoff;
  using detail::inv_reg;
  using detail::unit_or;
  using detail::value_of;
  using std::sqrt;

  FlatState<S> out;
  bool inputs_finite = true;
  for (int i = 0; i < 3; ++i) {
    inputs_finite = inputs_finite && std::isfinite(value_of(v(i))) &&
                    std::isfinite(value_of(a(i))) && std::isfinite(value_of(j(i)));
  }
  if (!inputs_finite) {
    // Hover at rest: the only state that is safe to command without knowing the trajectory.
    const Vec3<S> zero = Vec3<S>::Zero();
    FlatState<S> hover = forward<S>(zero, zero, zero, cfg);
    hover.finite = false;
    return hover;
  }

  constexpr double kMinScale = 1e-9;  // keeps an invalid (zero) config from dividing by zero
  const double speed_blend = std::max(cfg.direction_blend_speed_mps, kMinScale);
  const double lateral_blend = std::max(cfg.lateral_blend_acc_mps2, kMinScale);
  const double rate_speed = std::max(cfg.rate_reg_speed_mps, kMinScale);
  const double rate_lateral = std::max(cfg.rate_reg_lateral_acc_mps2, kMinScale);
  const double alpha_reg = std::max(cfg.alpha_reg_acc_mps2, kMinScale);
  const PhiCoefficients& phi = cfg.phi;

  const Vec3<S> g = constant_vec<S>(0.0, 0.0, cfg.gravity_mps2);
  const Vec3<S> up = constant_vec<S>(0.0, 0.0, -1.0);
  const Vec3<S> down = constant_vec<S>(0.0, 0.0, 1.0);
  const Eigen::Vector3d hd = hover_heading(cfg);
  const Vec3<S> h = constant_vec<S>(hd.x(), hd.y(), 0.0);
  const Vec3<S> right_wing = constant_vec<S>(-hd.y(), hd.x(), 0.0);  // e_z x h

  const Vec3<S> ap = a - g;
  const S speed2 = v.squaredNorm();
  const S speed = detail::safe_norm(v);

  // 1. forward axis: hover heading projected perpendicular to a_p, blended in at rest.
  const Vec3<S> ap_dir = unit_or(ap, up);
  const Vec3<S> down_perp = unit_or(Vec3<S>(down - down.dot(ap_dir) * ap_dir), h);
  const Vec3<S> h_perp = unit_or(Vec3<S>(h - h.dot(ap_dir) * ap_dir), down_perp);
  const S w_speed = cutoff(S(speed / speed_blend));
  out.x_s = unit_or(Vec3<S>(v + (speed_blend * w_speed) * h_perp), h_perp);

  // 2. belly axis: minus the lateral proper acceleration, hover belly blended in as it vanishes.
  const Vec3<S> ap_lat = ap - out.x_s.dot(ap) * out.x_s;
  const Vec3<S> z_alt = unit_or(Vec3<S>(h.cross(out.x_s)), down);
  const Vec3<S> z_ref = unit_or(Vec3<S>(out.x_s.cross(right_wing)), z_alt);
  const S w_lat = cutoff(S(detail::safe_norm(ap_lat) / lateral_blend));
  out.z_s = unit_or(Vec3<S>(-ap_lat + (lateral_blend * w_lat) * z_ref), z_ref);
  out.y_s = out.z_s.cross(out.x_s);

  // Proper acceleration in S (eq. df-ap-transform) and stability-frame rates (eq. df-omega-s).
  out.ap_sx = out.x_s.dot(ap);
  out.ap_sz = out.z_s.dot(ap);
  const S inv_speed = detail::inv_reg_magnitude(speed, rate_speed);
  const S omega_sz = out.y_s.dot(g) * inv_speed;
  const S omega_sy = -out.z_s.dot(a) * inv_speed;
  const S omega_sx = (out.ap_sx * omega_sz - out.y_s.dot(j)) * inv_reg(out.ap_sz, rate_lateral);
  out.omega_s = Vec3<S>(omega_sx, omega_sy, omega_sz);
  out.ap_dot_sx = out.x_s.dot(j) - omega_sy * out.ap_sz;  // eq. df-ap-S-dot
  out.ap_dot_sz = out.z_s.dot(j) + omega_sy * out.ap_sx;

  out.speed_mps = speed;
  out.tangential_acc_mps2 = out.x_s.dot(a);
  const S speed_rate2 = 2.0 * v.dot(a);  // d(V^2)/dt = 2 V dV/dt

  // Angle of attack (eq. alpha-cal-phi) and its rate (eq. alpha-dot-phi).
  const S num = phi.phi31 * speed2 - out.ap_sz;
  const S den = out.ap_sx - phi.phi33 * speed2;
  const S num_dot = phi.phi31 * speed_rate2 - out.ap_dot_sz;
  const S den_dot = out.ap_dot_sx - phi.phi33 * speed_rate2;
  out.alpha_rad = detail::atan2_s(num, den);
  const S r2 = num * num + den * den;
  S cos_a(1.0), sin_a(0.0), r(0.0);  // N = D = 0: alpha = 0 (point singularity, see header)
  if (value_of(r2) > detail::kTinySq) {
    r = sqrt(r2);
    cos_a = den / r;
    sin_a = num / r;
  }
  out.alpha_dot_radps = (den * num_dot - num * den_dot) * detail::inv_sq_reg(r2, r, alpha_reg);

  // Attitude R_B = R_S SR_B(alpha) (eq. transformtion-S-B) and thrust (x_b row of phi model).
  const Vec3<S> x_b = cos_a * out.x_s - sin_a * out.z_s;
  const Vec3<S> z_b = sin_a * out.x_s + cos_a * out.z_s;
  out.R_b.col(0) = x_b;
  out.R_b.col(1) = out.y_s;
  out.R_b.col(2) = z_b;
  out.thrust_acc_mps2 =
      (out.ap_sx - phi.phi11 * speed2) * cos_a - (out.ap_sz + phi.phi13 * speed2) * sin_a;

  // Body rates (eq. omega-b): Omega_B = SR_B^T Omega_s + alpha_dot e_y.
  out.omega_b_radps = Vec3<S>(cos_a * omega_sx - sin_a * omega_sz, omega_sy + out.alpha_dot_radps,
                              sin_a * omega_sx + cos_a * omega_sz);
  return out;
}

// Jacobian of the planner's constrained outputs with respect to (v, a, j).
struct FlatJacobian {
  FlatState<double> value;
  // rows: (tangential_acc, ap_sx, omega_bx, omega_by, omega_bz, thrust_acc); columns: (v, a, j).
  Eigen::Matrix<double, 6, 9> d_out_d_vaj;
};

namespace detail {
using Ad9 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;

template <class S>
Vec3<double> values(const Vec3<S>& x) {
  return {value_of(x(0)), value_of(x(1)), value_of(x(2))};
}
}  // namespace detail

// Forward-mode autodiff (Eigen AutoDiffScalar, fixed 9-vector of derivatives): no allocation.
inline FlatJacobian forward_with_jacobian(const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& j, const FlatnessConfig& cfg) {
  using detail::Ad9;
  using detail::value_of;
  using detail::values;
  Vec3<Ad9> v_ad, a_ad, j_ad;
  for (int i = 0; i < 3; ++i) {
    v_ad(i) = Ad9(v(i), 9, i);
    a_ad(i) = Ad9(a(i), 9, 3 + i);
    j_ad(i) = Ad9(j(i), 9, 6 + i);
  }
  const FlatState<Ad9> s = forward<Ad9>(v_ad, a_ad, j_ad, cfg);

  FlatJacobian out;
  FlatState<double>& d = out.value;
  d.x_s = values(s.x_s);
  d.y_s = values(s.y_s);
  d.z_s = values(s.z_s);
  d.ap_sx = value_of(s.ap_sx);
  d.ap_sz = value_of(s.ap_sz);
  d.ap_dot_sx = value_of(s.ap_dot_sx);
  d.ap_dot_sz = value_of(s.ap_dot_sz);
  d.omega_s = values(s.omega_s);
  d.speed_mps = value_of(s.speed_mps);
  d.tangential_acc_mps2 = value_of(s.tangential_acc_mps2);
  d.alpha_rad = value_of(s.alpha_rad);
  d.alpha_dot_radps = value_of(s.alpha_dot_radps);
  for (int c = 0; c < 3; ++c) d.R_b.col(c) = values(Vec3<Ad9>(s.R_b.col(c)));
  d.thrust_acc_mps2 = value_of(s.thrust_acc_mps2);
  d.omega_b_radps = values(s.omega_b_radps);
  d.finite = s.finite;

  out.d_out_d_vaj.row(0) = s.tangential_acc_mps2.derivatives().transpose();
  out.d_out_d_vaj.row(1) = s.ap_sx.derivatives().transpose();
  for (int i = 0; i < 3; ++i)
    out.d_out_d_vaj.row(2 + i) = s.omega_b_radps(i).derivatives().transpose();
  out.d_out_d_vaj.row(5) = s.thrust_acc_mps2.derivatives().transpose();
  return out;
}

}  // namespace apflight::flatness
