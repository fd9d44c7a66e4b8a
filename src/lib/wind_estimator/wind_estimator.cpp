// SPDX-License-Identifier: BSD-3-Clause
#include "wind_estimator/wind_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "validation/checks.hpp"

namespace apflight::wind_estimator {

namespace {

using validation::positive;

// Eigenvalues (smaller, larger) of a symmetric 2x2 matrix.
Eigen::Vector2d eigenvalues(const Eigen::Matrix2d& m) {
  const double mean = 0.5 * (m(0, 0) + m(1, 1));
  const double half_diff = 0.5 * (m(0, 0) - m(1, 1));
  const double r = std::sqrt(half_diff * half_diff + m(0, 1) * m(0, 1));
  return Eigen::Vector2d(mean - r, mean + r);
}

// A larger lateral bias than this is no IMU's: the filter has diverged.
constexpr double kMaxLateralBiasMps2 = 2.0;

}  // namespace

LateralForceModel lateral_force_model(const Eigen::Quaterniond& attitude,
                                      const Eigen::Vector3d& velocity_ned_mps,
                                      const StateVec& state) {
  LateralForceModel m;
  const Eigen::Vector3d va_ned = velocity_ned_mps - Eigen::Vector3d(state.x(), state.y(), 0.0);
  m.airspeed_mps = va_ned.norm();
  if (!(m.airspeed_mps > 0.0)) return m;
  const Eigen::Vector3d yb = attitude.toRotationMatrix().col(1);
  const double va_y = yb.dot(va_ned);
  const double k = std::exp(state.z());
  const double side = -k * m.airspeed_mps * va_y;
  m.force_mps2 = side + state(3);
  // dV/dw = -(v - w)_NE / V and dv_y/dw = -y_b,NE.
  m.jacobian(0) = k * (va_ned.x() * va_y / m.airspeed_mps + m.airspeed_mps * yb.x());
  m.jacobian(1) = k * (va_ned.y() * va_y / m.airspeed_mps + m.airspeed_mps * yb.y());
  m.jacobian(2) = side;
  m.jacobian(3) = 1.0;
  return m;
}

bool valid(const WindEstimatorParams& p) {
  return p.decimation_samples >= 1 && positive(p.imu_period_s) &&
         positive(p.lateral_force_noise_mps2) && positive(p.wind_random_walk_mps_rts) &&
         positive(p.initial_wind_std_mps) && positive(p.initial_gain_per_m) &&
         positive(p.gain_log_std) && positive(p.gain_log_random_walk_rts) &&
         positive(p.lateral_bias_std_mps2) && positive(p.lateral_bias_random_walk_mps2_rts) &&
         positive(p.min_airspeed_mps) && positive(p.valid_std_mps) && positive(p.max_wind_mps) &&
         positive(p.innovation_gate_sigma) && positive(p.airspeed_noise_mps) &&
         positive(p.pitot_fail_s) && positive(p.pitot_nis_time_constant_s) &&
         positive(p.pitot_max_mean_nis) && positive(p.pitot_stuck_window_s) &&
         positive(p.pitot_stuck_range_mps) && positive(p.pitot_stuck_excitation_mps) &&
         positive(p.use_ramp_s) && std::isfinite(p.zero_speed_mps) && p.zero_speed_mps >= 0.0 &&
         std::isfinite(p.full_speed_mps) && p.full_speed_mps > p.zero_speed_mps;
}

WindEstimator::WindEstimator(const WindEstimatorParams& params)
    : p_(params), params_ok_(valid(params)) {
  reset();
}

void WindEstimator::reset() {
  x_ = StateVec(0.0, 0.0, params_ok_ ? std::log(p_.initial_gain_per_m) : 0.0, 0.0);
  const double s_w = params_ok_ ? p_.initial_wind_std_mps : 1.0;
  const double s_k = params_ok_ ? p_.gain_log_std : 1.0;
  const double s_b = params_ok_ ? p_.lateral_bias_std_mps2 : 1.0;
  P_ = StateVec(s_w * s_w, s_w * s_w, s_k * s_k, s_b * s_b).asDiagonal();
  window_count_ = 0;
  window_fy_sum_ = 0.0;
  have_airspeed_ = false;
  pitot_rejected_s_ = 0.0;
  pitot_nis_ = 0.0;
  stuck_window_ = StuckWindow{};
  const uint32_t resets = est_.resets;
  const bool pitot_failed = est_.pitot_failed;
  est_ = WindEstimate{};
  est_.resets = resets;
  est_.pitot_failed = pitot_failed;  // a failed pitot stays dropped for the flight
  est_.side_force_gain_per_m = std::exp(x_(2));
}

void WindEstimator::add_airspeed_sample(double airspeed_x_mps) {
  if (!std::isfinite(airspeed_x_mps)) {
    est_.pitot_failed = true;
    return;
  }
  airspeed_x_mps_ = airspeed_x_mps;
  have_airspeed_ = true;
}

// Ground speed or estimated airspeed above the bound: the estimated airspeed alone would stop
// the fusion for good once a bad sensor has dragged the estimate towards the ground velocity.
bool WindEstimator::wing_borne(const WindInput& in, double estimated_airspeed_mps) const {
  return in.velocity_ned_mps.norm() >= p_.min_airspeed_mps ||
         estimated_airspeed_mps >= p_.min_airspeed_mps;
}

WindEstimator::Vec3 WindEstimator::air_velocity_ned(const WindInput& in) const {
  return in.velocity_ned_mps - Vec3(x_.x(), x_.y(), 0.0);
}

bool WindEstimator::add_imu_sample(const WindInput& in) {
  if (!params_ok_) return false;
  const bool usable = in.state_valid && in.attitude.coeffs().allFinite() &&
                      in.velocity_ned_mps.allFinite() && in.specific_force_b_mps2.allFinite();
  if (!usable) return false;
  window_fy_sum_ += in.specific_force_b_mps2.y();
  if (++window_count_ < p_.decimation_samples) return false;
  const double mean_fy = window_fy_sum_ / window_count_;
  window_count_ = 0;
  window_fy_sum_ = 0.0;

  const double dt_s = p_.decimation_samples * p_.imu_period_s;
  predict(dt_s);
  WindInput n = in;
  n.attitude.normalize();
  fuse_lateral_force(n, mean_fy);
  est_.pitot_in_use = false;
  if (have_airspeed_ && !est_.pitot_failed) {
    fuse_airspeed(n);
    have_airspeed_ = false;
  }
  check_and_publish(n);
  const double ramp = dt_s / p_.use_ramp_s;
  est_.use_weight = std::clamp(est_.use_weight + (est_.in_use ? ramp : -ramp), 0.0, 1.0);
  return true;
}

void WindEstimator::predict(double dt_s) {
  const double q_w = p_.wind_random_walk_mps_rts * p_.wind_random_walk_mps_rts * dt_s;
  P_(0, 0) += q_w;
  P_(1, 1) += q_w;
  // ln k is unobservable while coordinated (f_y ~ 0): its variance is held at the prior's.
  const double var_k_max = p_.gain_log_std * p_.gain_log_std;
  P_(2, 2) = std::min(P_(2, 2) + p_.gain_log_random_walk_rts * p_.gain_log_random_walk_rts * dt_s,
                      var_k_max);
  P_(3, 3) += p_.lateral_bias_random_walk_mps2_rts * p_.lateral_bias_random_walk_mps2_rts * dt_s;
}

void WindEstimator::fuse_lateral_force(const WindInput& in, double mean_fy_mps2) {
  const LateralForceModel m = lateral_force_model(in.attitude, in.velocity_ned_mps, x_);
  if (!wing_borne(in, m.airspeed_mps)) return;
  const double r = p_.lateral_force_noise_mps2 * p_.lateral_force_noise_mps2;
  est_.lateral_innovation_mps2 = mean_fy_mps2 - m.force_mps2;
  if (scalar_update(est_.lateral_innovation_mps2, m.jacobian, r, &est_.lateral_test_ratio)) {
    ++est_.fused;
  } else {
    ++est_.rejected;
  }
}

void WindEstimator::fuse_airspeed(const WindInput& in) {
  const Vec3 xb = in.attitude.toRotationMatrix().col(0);
  const Vec3 va_ned = air_velocity_ned(in);
  if (!wing_borne(in, va_ned.norm())) return;
  const Eigen::RowVector4d H(-xb.x(), -xb.y(), 0.0, 0.0);
  const double r = p_.airspeed_noise_mps * p_.airspeed_noise_mps;
  est_.airspeed_innovation_mps = airspeed_x_mps_ - xb.dot(va_ned);
  const double dt_s = p_.decimation_samples * p_.imu_period_s;
  const bool accepted =
      scalar_update(est_.airspeed_innovation_mps, H, r, &est_.airspeed_test_ratio);
  // Normalised innovation squared (1 on average for a consistent sensor), low-passed.
  const double gate2 = p_.innovation_gate_sigma * p_.innovation_gate_sigma;
  const double nis = std::min(est_.airspeed_test_ratio * gate2, 100.0);
  pitot_nis_ += std::min(1.0, dt_s / p_.pitot_nis_time_constant_s) * (nis - pitot_nis_);
  if (accepted) {
    ++est_.fused;
    pitot_rejected_s_ = 0.0;
    est_.pitot_in_use = true;
  } else {
    ++est_.rejected;
    pitot_rejected_s_ += dt_s;
  }
  if (pitot_rejected_s_ >= p_.pitot_fail_s || pitot_nis_ > p_.pitot_max_mean_nis ||
      pitot_stuck(airspeed_x_mps_, xb.dot(in.velocity_ned_mps), dt_s))
    drop_pitot();
}

// predicted_mps: the ground velocity along x_b, not the estimate's air velocity (which a stuck
// pitot drags along with it): in wind it moves with the heading as the true airspeed does.
bool WindEstimator::pitot_stuck(double reading_mps, double predicted_mps, double dt_s) {
  StuckWindow& w = stuck_window_;
  if (w.elapsed_s == 0.0) {
    w.reading_min = w.reading_max = reading_mps;
    w.predicted_min = w.predicted_max = predicted_mps;
  }
  w.reading_min = std::min(w.reading_min, reading_mps);
  w.reading_max = std::max(w.reading_max, reading_mps);
  w.predicted_min = std::min(w.predicted_min, predicted_mps);
  w.predicted_max = std::max(w.predicted_max, predicted_mps);
  w.elapsed_s += dt_s;
  if (w.elapsed_s < p_.pitot_stuck_window_s) return false;
  const bool stuck = w.reading_max - w.reading_min < p_.pitot_stuck_range_mps &&
                     w.predicted_max - w.predicted_min > p_.pitot_stuck_excitation_mps;
  w = StuckWindow{};
  return stuck;
}

void WindEstimator::drop_pitot() {
  est_.pitot_failed = true;
  est_.pitot_in_use = false;
  // The wind it shaped is not trusted: its uncertainty goes back to the prior's, so the estimate
  // is invalid (its share in the models ramps out, no step) until the side force alone has
  // re-converged it.
  const double var = p_.initial_wind_std_mps * p_.initial_wind_std_mps;
  P_(0, 0) = std::max(P_(0, 0), var);
  P_(1, 1) = std::max(P_(1, 1), var);
}

bool WindEstimator::scalar_update(double innovation, const Eigen::RowVector4d& H, double noise_var,
                                  double* test_ratio) {
  const StateVec PHt = P_ * H.transpose();
  const double s = H.dot(PHt) + noise_var;
  const double gate = p_.innovation_gate_sigma;
  *test_ratio = innovation * innovation / (gate * gate * s);
  if (!(*test_ratio <= 1.0)) return false;
  const StateVec K = PHt / s;
  x_ += K * innovation;
  // Joseph form: stays symmetric positive definite with round-off.
  const Mat4 I_KH = Mat4::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + (noise_var * K) * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return true;
}

void WindEstimator::check_and_publish(const WindInput& in) {
  const bool sane = x_.allFinite() && P_.allFinite() && x_.head<2>().norm() <= p_.max_wind_mps &&
                    x_(2) < 5.0 && x_(2) > -20.0 && std::fabs(x_(3)) <= kMaxLateralBiasMps2;
  if (!sane) {
    ++est_.resets;
    reset();
  }
  est_.wind_ned_mps = Vec3(x_.x(), x_.y(), 0.0);
  est_.covariance_m2ps2 = P_.topLeftCorner<2, 2>();
  est_.side_force_gain_per_m = std::exp(x_(2));
  est_.lateral_bias_mps2 = x_(3);
  const Eigen::Vector2d eig = eigenvalues(est_.covariance_m2ps2);
  const double bound = p_.valid_std_mps * p_.valid_std_mps;
  est_.valid = sane && eig(1) <= bound;
  // In use: the span component is determined up to the side-force gain (the covariance given
  // k). Coordinating with it excites the sideslip that separates k from the wind, and the loop's
  // fixed point does not depend on k.
  const Eigen::Matrix2d given_k =
      est_.covariance_m2ps2 - P_.block<2, 1>(0, 2) * P_.block<1, 2>(2, 0) / P_(2, 2);
  est_.in_use = sane && eigenvalues(given_k)(0) <= bound;
  const Vec3 used = est_.valid ? est_.wind_ned_mps : Vec3::Zero();
  est_.airspeed_mps = (in.velocity_ned_mps - used).norm();
}

Eigen::Vector3d WindEstimator::model_wind_ned_mps(double ground_speed_mps) const {
  if (!params_ok_ || !std::isfinite(ground_speed_mps)) return Vec3::Zero();
  const double fade = std::clamp(
      (ground_speed_mps - p_.zero_speed_mps) / (p_.full_speed_mps - p_.zero_speed_mps), 0.0, 1.0);
  return (est_.use_weight * fade) * est_.wind_ned_mps;
}

}  // namespace apflight::wind_estimator
