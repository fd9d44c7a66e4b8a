// SPDX-License-Identifier: BSD-3-Clause
#include "model_flatness/model_flatness.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace apflight::model_flatness {

Eigen::Vector3d aero_accel_b(const aero::AeroModel& model, double mass_kg, double speed_mps,
                             double alpha_rad) {
  const Eigen::Vector3d v_b(speed_mps * std::cos(alpha_rad), 0.0, speed_mps * std::sin(alpha_rad));
  return model.wrench(v_b).force_b_n / mass_kg;
}

namespace {

double residual(const aero::AeroModel& model, double mass_kg, double speed_mps, double ap_sx,
                double ap_sz, double alpha_rad) {
  return ap_sz * std::cos(alpha_rad) + ap_sx * std::sin(alpha_rad) -
         aero_accel_b(model, mass_kg, speed_mps, alpha_rad).z();
}

}  // namespace

double solve_alpha(const aero::AeroModel& model, double mass_kg, double speed_mps, double ap_sx,
                   double ap_sz, double alpha_guess_rad, bool* found, double window_rad) {
  *found = false;
  if (!std::isfinite(speed_mps) || !std::isfinite(ap_sx) || !std::isfinite(ap_sz) ||
      !std::isfinite(alpha_guess_rad) || mass_kg <= 0.0)
    return std::isfinite(alpha_guess_rad) ? alpha_guess_rad : 0.0;
  constexpr double kStep = 3.0 * M_PI / 180.0;
  const int steps = std::clamp(static_cast<int>(std::ceil(window_rad / kStep)), 1, 60);
  const auto h = [&](double a) { return residual(model, mass_kg, speed_mps, ap_sx, ap_sz, a); };
  const double h0 = h(alpha_guess_rad);
  if (h0 == 0.0) {
    *found = true;
    return alpha_guess_rad;
  }
  // Scan outwards, alternating sides, so the bracket found first is the one nearest the guess.
  double lo = 0.0, hi = 0.0, h_lo = 0.0;
  double best = alpha_guess_rad, h_best = std::abs(h0);
  const auto keep_best = [&](double a, double ha) {
    if (std::abs(ha) < h_best) best = a, h_best = std::abs(ha);
  };
  bool bracketed = false;
  double prev_up = alpha_guess_rad, h_prev_up = h0, prev_dn = alpha_guess_rad, h_prev_dn = h0;
  for (int i = 1; i <= steps && !bracketed; ++i) {
    const double up = alpha_guess_rad + i * kStep, h_up = h(up);
    keep_best(up, h_up);
    if ((h_up <= 0.0) != (h_prev_up <= 0.0)) {
      lo = prev_up, hi = up, h_lo = h_prev_up, bracketed = true;
      break;
    }
    prev_up = up, h_prev_up = h_up;
    const double dn = alpha_guess_rad - i * kStep, h_dn = h(dn);
    keep_best(dn, h_dn);
    if ((h_dn <= 0.0) != (h_prev_dn <= 0.0)) {
      lo = dn, hi = prev_dn, h_lo = h_dn, bracketed = true;
      break;
    }
    prev_dn = dn, h_prev_dn = h_dn;
  }
  if (!bracketed) return best;
  for (int it = 0; it < 60 && hi - lo > 1e-9; ++it) {
    const double mid = 0.5 * (lo + hi), h_mid = h(mid);
    if ((h_mid <= 0.0) == (h_lo <= 0.0)) {
      lo = mid, h_lo = h_mid;
    } else {
      hi = mid;
    }
  }
  *found = true;
  return 0.5 * (lo + hi);
}

ModelAttitude attitude(const aero::AeroModel& model, double mass_kg,
                       const flatness::FlatState<double>& fs, double alpha_guess_rad,
                       double window_rad) {
  ModelAttitude out;
  const double V = fs.speed_mps;
  out.alpha_rad = solve_alpha(model, mass_kg, V, fs.ap_sx, fs.ap_sz, alpha_guess_rad,
                              &out.root_found, window_rad);
  const double c = std::cos(out.alpha_rad), s = std::sin(out.alpha_rad);
  // R_B = R_S SR_B(alpha): x_b = c x_s - s z_s, y_b = y_s, z_b = s x_s + c z_s.
  out.R_b.col(0) = c * fs.x_s - s * fs.z_s;
  out.R_b.col(1) = fs.y_s;
  out.R_b.col(2) = s * fs.x_s + c * fs.z_s;
  // x_b row of a_p = a_T e_x + f_a / m.
  out.thrust_acc_mps2 =
      fs.ap_sx * c - fs.ap_sz * s - aero_accel_b(model, mass_kg, V, out.alpha_rad).x();
  return out;
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  double angle = aa.angle();
  if (angle > M_PI) angle -= 2.0 * M_PI;
  return angle * aa.axis();
}

Eigen::Vector3d attitude_rate_command(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_des,
                                      const Eigen::Vector3d& omega_ff_radps,
                                      const Eigen::Vector3d& gain_per_s,
                                      const Eigen::Vector3d& rate_max_radps) {
  const Eigen::Vector3d e_R = rotation_log(R_des.transpose() * R);
  Eigen::Vector3d rate = R.transpose() * R_des * omega_ff_radps - gain_per_s.cwiseProduct(e_R);
  for (int i = 0; i < 3; ++i) rate[i] = std::clamp(rate[i], -rate_max_radps[i], rate_max_radps[i]);
  return rate;
}

}  // namespace apflight::model_flatness
