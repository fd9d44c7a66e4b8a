// SPDX-License-Identifier: BSD-3-Clause
#include "ekf/ekf.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace apflight::ekf {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kNeverS = 1e9;  // "time since" for something that never happened

std::uint64_t to_micros(double seconds) {
  return static_cast<std::uint64_t>(std::llround(std::max(seconds, 0.0) * 1e6));
}

// Variance bounds per error-state group: floors keep P positive definite against round-off
// (a variance can never collapse to zero), ceilings keep it meaningful when unaided.
struct VarianceBounds {
  double floor;
  double ceiling;
};
constexpr VarianceBounds kBounds[kNumStates] = {
    {1e-9, 1e6},   {1e-9, 1e6},   {1e-9, 1e6},    // position, m^2
    {1e-9, 1e4},   {1e-9, 1e4},   {1e-9, 1e4},    // velocity, (m/s)^2
    {1e-12, 1.0},  {1e-12, 1.0},  {1e-12, 1.0},   // attitude, rad^2
    {1e-14, 1e-2}, {1e-14, 1e-2}, {1e-14, 1e-2},  // gyro bias, (rad/s)^2
    {1e-12, 4.0},  {1e-12, 4.0},  {1e-12, 4.0},   // accel bias, (m/s^2)^2
    {1e-9, 1e4}};                                 // baro offset, m^2

double std_or_fallback(double reported, double floor, double fallback) {
  return (std::isfinite(reported) && reported > 0.0) ? std::max(reported, floor) : fallback;
}

}  // namespace

const char* validate(const EkfConfig& c) {
  const double noise[] = {c.gyro_noise_radps_rthz, c.accel_noise_mps2_rthz,
                          c.gyro_bias_rw_radps2_rthz, c.accel_bias_rw_mps3_rthz,
                          c.baro_bias_rw_mps_rthz};
  for (double n : noise) {
    if (!std::isfinite(n) || n <= 0.0) return "IMU/bias noise densities must be finite and > 0";
  }
  const double meas[] = {c.gnss_pos_std_floor_m,
                         c.gnss_vel_std_floor_mps,
                         c.gnss_pos_std_fallback_m,
                         c.gnss_vel_std_fallback_mps,
                         c.baro_noise_m,
                         c.mag_noise,
                         c.fake_pos_std_m,
                         c.fake_pos_std_on_ground_m};
  for (double n : meas) {
    if (!std::isfinite(n) || n <= 0.0) return "measurement noise values must be finite and > 0";
  }
  const double gates[] = {c.gnss_pos_gate, c.gnss_vel_gate, c.baro_gate, c.mag_gate};
  for (double g : gates) {
    if (!(g > 0.0)) return "chi-square gates must be > 0";
  }
  if (!(c.gravity_mps2 > 0.0) || !std::isfinite(c.gravity_mps2)) return "gravity must be > 0";
  if (!c.gnss_antenna_pos_body_m.allFinite()) return "GNSS lever arm must be finite";
  if (!std::isfinite(c.mag_declination_rad) || !std::isfinite(c.mag_inclination_rad) ||
      std::abs(c.mag_inclination_rad) > 1.55) {
    return "magnetic declination/inclination must be finite, |inclination| < 1.55 rad";
  }
  if (!(c.imu_dt_nominal_s > 0.0) || !(c.imu_dt_max_s >= c.imu_dt_nominal_s)) {
    return "need 0 < imu_dt_nominal_s <= imu_dt_max_s";
  }
  if (!(c.fusion_delay_s >= 0.0) ||
      c.fusion_delay_s / c.imu_dt_nominal_s > static_cast<double>(Ekf::kImuBufferSize - 8)) {
    return "fusion_delay_s negative or longer than the IMU buffer";
  }
  if (!(c.max_measurement_late_s >= 0.0) || !(c.gnss_timeout_s > 0.0) ||
      !(c.dead_reckoning_max_s >= c.gnss_timeout_s) || !(c.gnss_reset_timeout_s > 0.0) ||
      !(c.baro_reset_timeout_s > 0.0) || !(c.fake_pos_interval_s > 0.0)) {
    return "timeouts must be positive (dead_reckoning_max_s >= gnss_timeout_s)";
  }
  if (c.align_imu_samples < 1 || !(c.align_accel_tol_mps2 > 0.0) ||
      !(c.align_gyro_tol_radps > 0.0) || !(c.align_mean_accel_tol_mps2 > 0.0) ||
      !(c.align_mean_gyro_tol_radps > 0.0)) {
    return "alignment settings must be positive";
  }
  const double init[] = {c.init_pos_std_m,           c.init_vel_std_mps,
                         c.init_tilt_std_rad,        c.init_yaw_std_rad,
                         c.init_gyro_bias_std_radps, c.init_accel_bias_std_mps2,
                         c.init_baro_bias_std_m,     c.attitude_valid_std_rad,
                         c.velocity_valid_std_mps,   c.position_valid_std_m};
  for (double s : init) {
    if (!std::isfinite(s) || s <= 0.0) return "initial/validity standard deviations must be > 0";
  }
  if (!std::isfinite(c.specific_force_lpf_hz)) return "specific_force_lpf_hz must be finite";
  const double adapt[] = {c.bias_adapt_tau_s,
                          c.bias_adapt_off,
                          c.bias_adapt_nis_cap,
                          c.gyro_bias_step_std_radps,
                          c.accel_bias_step_std_mps2,
                          c.gyro_bias_adapt_rw_radps2_rthz,
                          c.accel_bias_adapt_rw_mps3_rthz,
                          c.clipped_accel_noise_mps2_rthz,
                          c.clipping_hold_s};
  for (double a : adapt) {
    if (!std::isfinite(a) || a <= 0.0) return "bias adaptation and clipping settings must be > 0";
  }
  if (!(c.bias_adapt_on > c.bias_adapt_off) || !std::isfinite(c.bias_adapt_on)) {
    return "need bias_adapt_on > bias_adapt_off";
  }
  return nullptr;
}

Ekf::Ekf(const EkfConfig& config) : config_error_(validate(config)) {
  config_ = config_error_ == nullptr ? config : EkfConfig{};
  earth_field_dir_ned_ =
      earth_field_direction(config_.mag_declination_rad, config_.mag_inclination_rad);
  reset();
}

void Ekf::reset() {
  state_ = NominalState{};
  output_state_ = NominalState{};
  P_ = initial_covariance();
  output_ = EkfOutput{};
  status_ = EkfStatus{};
  status_.time_since_gnss_s = kNeverS;
  imu_buffer_.clear();
  gnss_buffer_.clear();
  baro_buffer_.clear();
  mag_buffer_.clear();
  have_last_imu_ = false;
  last_imu_time_us_ = 0;
  horizon_gyro_radps_.setZero();
  horizon_dt_s_ = config_.imu_dt_nominal_s;
  align_count_ = 0;
  align_accel_sum_.setZero();
  align_gyro_sum_.setZero();
  have_align_mag_ = false;
  have_align_baro_ = false;
  gnss_aligned_ = false;
  last_gnss_fused_us_ = last_gnss_pos_fused_us_ = last_gnss_vel_fused_us_ = 0;
  last_baro_fused_us_ = 0;
  last_fake_pos_us_ = 0;
  fake_pos_ned_m_.setZero();
  lpf_initialised_ = false;
  specific_force_lpf_.setZero();
  last_clip_us_ = 0;
  adapting_gyro_bias_ = false;
}

Covariance Ekf::initial_covariance() const {
  StateVector sd;
  const auto& c = config_;
  sd << Vector3d::Constant(c.init_pos_std_m), Vector3d::Constant(c.init_vel_std_mps),
      c.init_tilt_std_rad, c.init_tilt_std_rad, c.init_yaw_std_rad,
      Vector3d::Constant(c.init_gyro_bias_std_radps),
      Vector3d::Constant(c.init_accel_bias_std_mps2), c.init_baro_bias_std_m;
  return sd.cwiseProduct(sd).asDiagonal();
}

void Ekf::update(const ImuSample& imu) {
  if (!imu.gyro_radps.allFinite() || !imu.accel_mps2.allFinite()) {
    ++status_.imu_rejected_nan;
    return;
  }
  double dt = config_.imu_dt_nominal_s;
  if (have_last_imu_) {
    if (imu.time_us <= last_imu_time_us_) {
      ++status_.imu_rejected_time;
      return;
    }
    dt = static_cast<double>(imu.time_us - last_imu_time_us_) * 1e-6;
    if (dt > config_.imu_dt_max_s) {
      dt = config_.imu_dt_max_s;
      ++status_.imu_dt_clamped;
    }
  }
  have_last_imu_ = true;
  last_imu_time_us_ = imu.time_us;
  const ImuDelta delta{imu.time_us, imu.gyro_radps, imu.accel_mps2, dt, imu.accel_clipped};
  if (imu.accel_clipped) {
    ++status_.accel_clipped;
    last_clip_us_ = imu.time_us;
  }
  status_.accel_clipping =
      status_.accel_clipped > 0 &&
      static_cast<double>(imu.time_us - last_clip_us_) * 1e-6 <= config_.clipping_hold_s;

  if (!status_.initialized) {
    accumulate_alignment(delta);
    if (status_.initialized) write_output(delta);
    return;
  }

  imu_buffer_.push_back(delta);
  output_state_ = propagate_nominal(output_state_, delta, config_.gravity_mps2);

  // Advance the fusion horizon; keep the buffer below capacity whatever the IMU rate.
  const std::uint64_t delay_us = to_micros(config_.fusion_delay_s);
  bool corrected = false;
  while (!imu_buffer_.empty() && (imu.time_us - imu_buffer_.front().time_us >= delay_us ||
                                  imu_buffer_.size() >= kImuBufferSize - 1)) {
    const ImuDelta oldest = imu_buffer_.front();
    imu_buffer_.pop_front();
    predict(oldest);
    corrected = fuse_due_measurements() || corrected;
  }
  if (corrected) {
    output_state_ = state_;
    for (std::size_t i = 0; i < imu_buffer_.size(); ++i) {
      output_state_ = propagate_nominal(output_state_, imu_buffer_[i], config_.gravity_mps2);
    }
  }
  update_status_flags();
  write_output(delta);
}

void Ekf::accumulate_alignment(const ImuDelta& imu) {
  const bool at_rest =
      std::abs(imu.accel_mps2.norm() - config_.gravity_mps2) < config_.align_accel_tol_mps2 &&
      imu.gyro_radps.norm() < config_.align_gyro_tol_radps;
  if (!at_rest) {
    align_count_ = 0;
    align_accel_sum_.setZero();
    align_gyro_sum_.setZero();
    return;
  }
  align_accel_sum_ += imu.accel_mps2;
  align_gyro_sum_ += imu.gyro_radps;
  ++align_count_;
  const bool mag_recent = have_align_mag_ && imu.time_us >= align_mag_.time_us &&
                          static_cast<double>(imu.time_us - align_mag_.time_us) * 1e-6 < 0.5;
  if (align_count_ < config_.align_imu_samples || !mag_recent) return;

  const Vector3d accel_mean = align_accel_sum_ / align_count_;
  const Vector3d gyro_mean = align_gyro_sum_ / align_count_;
  const bool mean_at_rest =
      std::abs(accel_mean.norm() - config_.gravity_mps2) < config_.align_mean_accel_tol_mps2 &&
      gyro_mean.norm() < config_.align_mean_gyro_tol_radps;
  Eigen::Quaterniond att;
  if (!mean_at_rest ||
      !align_attitude(accel_mean, align_mag_.field_body, earth_field_dir_ned_, att)) {
    align_count_ = 0;
    align_accel_sum_.setZero();
    align_gyro_sum_.setZero();
    return;
  }
  state_ = NominalState{};
  state_.att = att;
  state_.gyro_bias_radps = gyro_mean;  // at rest the true rate is ~0 (earth rate neglected)
  state_.baro_bias_m = have_align_baro_ ? align_baro_.height_m : 0.0;  // p_z = 0 at start
  P_ = initial_covariance();
  output_state_ = state_;
  imu_buffer_.clear();
  status_.initialized = true;
  status_.horizon_time_us = imu.time_us;
  horizon_gyro_radps_ = imu.gyro_radps;
  horizon_dt_s_ = imu.dt_s;
  last_fake_pos_us_ = imu.time_us;
  fake_pos_ned_m_ = state_.pos_ned_m;
  update_status_flags();
}

void Ekf::predict(const ImuDelta& imu) {
  const Covariance phi = error_transition(state_, imu);
  state_ = propagate_nominal(state_, imu, config_.gravity_mps2);
  Covariance phi_p;
  phi_p.noalias() = phi * P_;
  P_.noalias() = phi_p * phi.transpose();
  const auto& c = config_;
  const double accel_noise =
      imu.accel_clipped ? c.clipped_accel_noise_mps2_rthz : c.accel_noise_mps2_rthz;
  // Independent random walks add in variance.
  const bool gyro_adapt = status_.bias_adapting && adapting_gyro_bias_;
  const bool accel_adapt = status_.bias_adapting && !adapting_gyro_bias_;
  const double gyro_bias_rw =
      gyro_adapt ? std::hypot(c.gyro_bias_rw_radps2_rthz, c.gyro_bias_adapt_rw_radps2_rthz)
                 : c.gyro_bias_rw_radps2_rthz;
  const double accel_bias_rw =
      accel_adapt ? std::hypot(c.accel_bias_rw_mps3_rthz, c.accel_bias_adapt_rw_mps3_rthz)
                  : c.accel_bias_rw_mps3_rthz;
  add_process_noise(P_, imu.dt_s, c.gyro_noise_radps_rthz, accel_noise, gyro_bias_rw, accel_bias_rw,
                    c.baro_bias_rw_mps_rthz);
  condition_covariance();
  status_.horizon_time_us = imu.time_us;
  horizon_gyro_radps_ = imu.gyro_radps;
  horizon_dt_s_ = imu.dt_s;
}

bool Ekf::is_stale(std::uint64_t time_us) const {
  return time_us + to_micros(config_.max_measurement_late_s) < status_.horizon_time_us;
}

double Ekf::seconds_since(std::uint64_t then_us) const {
  const std::uint64_t now = status_.horizon_time_us;
  return now >= then_us ? static_cast<double>(now - then_us) * 1e-6 : 0.0;
}

bool Ekf::fuse_due_measurements() {
  // A sample is due when the horizon is within half an IMU period of its time of validity.
  const std::uint64_t due_us = status_.horizon_time_us + to_micros(0.5 * horizon_dt_s_);
  bool corrected = false;
  while (!gnss_buffer_.empty() && gnss_buffer_.front().time_us <= due_us) {
    const GnssSample s = gnss_buffer_.front();
    gnss_buffer_.pop_front();
    if (is_stale(s.time_us)) {
      ++status_.gnss_pos.stale;
    } else {
      corrected = fuse_gnss(s) || corrected;
    }
  }
  while (!baro_buffer_.empty() && baro_buffer_.front().time_us <= due_us) {
    const BaroSample s = baro_buffer_.front();
    baro_buffer_.pop_front();
    if (is_stale(s.time_us)) {
      ++status_.baro.stale;
    } else {
      corrected = fuse_baro(s) || corrected;
    }
  }
  while (!mag_buffer_.empty() && mag_buffer_.front().time_us <= due_us) {
    const MagSample s = mag_buffer_.front();
    mag_buffer_.pop_front();
    if (is_stale(s.time_us)) {
      ++status_.mag.stale;
    } else {
      corrected = fuse_mag(s) || corrected;
    }
  }
  // Not GNSS aided (never, or for longer than dead reckoning is trusted): a weak pseudo
  // measurement of a held position bounds velocity and keeps tilt observable (on the ground
  // waiting for a fix, or after a long outage), while position/velocity are flagged invalid.
  const bool gnss_aided =
      gnss_aligned_ && seconds_since(last_gnss_fused_us_) <= config_.dead_reckoning_max_s;
  if (gnss_aided) {
    fake_pos_ned_m_ = state_.pos_ned_m;
  } else if (seconds_since(last_fake_pos_us_) >= config_.fake_pos_interval_s) {
    fuse_fake_position();
    corrected = true;
  }
  return corrected;
}

template <int M>
bool Ekf::fuse(const Eigen::Matrix<double, M, kNumStates>& H, const Eigen::Matrix<double, M, 1>& r,
               const Eigen::Matrix<double, M, M>& R, double gate, FusionStats<M>* stats) {
  using MatM = Eigen::Matrix<double, M, M>;
  const Eigen::Matrix<double, kNumStates, M> PHt = P_ * H.transpose();
  MatM S = H * PHt + R;
  S = 0.5 * (S + S.transpose()).eval();
  const Eigen::LLT<MatM> llt(S);
  if (llt.info() != Eigen::Success || !r.allFinite()) {
    ++status_.numeric_errors;
    if (stats != nullptr) ++stats->invalid;
    return false;
  }
  const double nis = r.dot(llt.solve(r));
  if (stats != nullptr) {
    stats->innovation = r;
    stats->innovation_var = S.diagonal();
    stats->test_ratio = nis / gate;
    // Rejected samples count too (capped): a run of them is the clearest sign of a model
    // that has become too confident, e.g. after a bias step.
    monitor_innovation(nis / M, &stats->nis_lpf, &stats->nis_lpf_time_us);
  }
  if (!(nis <= gate)) {
    if (stats != nullptr) ++stats->rejected;
    return false;
  }
  // K = P H^T S^-1, via the Cholesky factor (S symmetric): K^T = S^-1 H P.
  const Eigen::Matrix<double, kNumStates, M> K = llt.solve(PHt.transpose()).transpose();
  const StateVector dx = K * r;
  if (!dx.allFinite()) {
    ++status_.numeric_errors;
    if (stats != nullptr) ++stats->invalid;
    return false;
  }
  state_ = box_plus(state_, dx);
  // Joseph form (I - KH) P (I - KH)^T + K R K^T: positive semi-definite for any gain.
  // Evaluated as factored products without forming I - KH (16 M^2-wide instead of 16^3):
  //   AP = P - K (H P),   AP A^T = AP - (AP H^T) K^T.
  Covariance AP = P_;
  AP.noalias() -= K * PHt.transpose();  // H P = (P H^T)^T, P symmetric
  const Eigen::Matrix<double, kNumStates, M> APHt = AP * H.transpose();
  P_ = AP;
  P_.noalias() -= APHt * K.transpose();
  P_.noalias() += K * R * K.transpose();
  condition_covariance();
  if (stats != nullptr) ++stats->accepted;
  return true;
}

bool Ekf::fuse_gnss(const GnssSample& s) {
  const Vector3d& lever = config_.gnss_antenna_pos_body_m;
  const std::uint64_t now = status_.horizon_time_us;
  bool fused = false;

  if (s.pos_ned_m.allFinite()) {
    Vector3d var;
    for (int i = 0; i < 3; ++i) {
      const double sd = std_or_fallback(s.pos_std_m(i), config_.gnss_pos_std_floor_m,
                                        config_.gnss_pos_std_fallback_m);
      var(i) = sd * sd;
    }
    const MeasurementModel<3> m = gnss_position_model(state_, lever);
    const Vector3d r = s.pos_ned_m - m.predicted;
    bool accepted = false;
    if (gnss_aligned_) {
      accepted =
          fuse<3>(m.H, r, Matrix3d(var.asDiagonal()), config_.gnss_pos_gate, &status_.gnss_pos);
    }
    if (!accepted &&
        (!gnss_aligned_ || seconds_since(last_gnss_pos_fused_us_) > config_.gnss_reset_timeout_s)) {
      // A reset after a rejection timeout: the likeliest cause is an accelerometer bias change.
      if (gnss_aligned_) reopen_bias(kAccelBias, config_.init_accel_bias_std_mps2);
      reset_position(s.pos_ned_m - state_.att * lever, var);
      accepted = true;
    }
    if (accepted) last_gnss_pos_fused_us_ = now;
    fused = fused || accepted;
  } else {
    ++status_.gnss_pos.invalid;
  }

  if (s.vel_ned_mps.allFinite()) {
    Vector3d var;
    for (int i = 0; i < 3; ++i) {
      const double sd = std_or_fallback(s.vel_std_mps(i), config_.gnss_vel_std_floor_mps,
                                        config_.gnss_vel_std_fallback_mps);
      var(i) = sd * sd;
    }
    const MeasurementModel<3> m = gnss_velocity_model(state_, horizon_gyro_radps_, lever);
    const Vector3d r = s.vel_ned_mps - m.predicted;
    bool accepted = false;
    if (gnss_aligned_) {
      accepted =
          fuse<3>(m.H, r, Matrix3d(var.asDiagonal()), config_.gnss_vel_gate, &status_.gnss_vel);
    }
    if (!accepted &&
        (!gnss_aligned_ || seconds_since(last_gnss_vel_fused_us_) > config_.gnss_reset_timeout_s)) {
      // A reset after a rejection timeout: the likeliest cause is an accelerometer bias change.
      if (gnss_aligned_) reopen_bias(kAccelBias, config_.init_accel_bias_std_mps2);
      reset_velocity(s.vel_ned_mps - (m.predicted - state_.vel_ned_mps), var);
      accepted = true;
    }
    if (accepted) last_gnss_vel_fused_us_ = now;
    fused = fused || accepted;
  } else {
    ++status_.gnss_vel.invalid;
  }

  if (fused) {
    gnss_aligned_ = true;
    last_gnss_fused_us_ = now;
  }
  return fused;
}

void Ekf::reset_position(const Vector3d& pos_ned_m, const Vector3d& var_m2) {
  // Keep the predicted baro height unchanged: the offset absorbs the vertical jump.
  state_.baro_bias_m += pos_ned_m.z() - state_.pos_ned_m.z();
  state_.pos_ned_m = pos_ned_m;
  P_.middleRows<3>(kPos).setZero();
  P_.middleCols<3>(kPos).setZero();
  P_.block<3, 3>(kPos, kPos) = var_m2.asDiagonal();
  ++status_.gnss_resets;
}

void Ekf::reset_velocity(const Vector3d& vel_ned_mps, const Vector3d& var_m2ps2) {
  state_.vel_ned_mps = vel_ned_mps;
  P_.middleRows<3>(kVel).setZero();
  P_.middleCols<3>(kVel).setZero();
  P_.block<3, 3>(kVel, kVel) = var_m2ps2.asDiagonal();
  ++status_.gnss_resets;
}

bool Ekf::fuse_baro(const BaroSample& s) {
  if (!std::isfinite(s.height_m)) {
    ++status_.baro.invalid;
    return false;
  }
  const MeasurementModel<1> m = baro_model(state_);
  const Eigen::Matrix<double, 1, 1> r(s.height_m - m.predicted(0));
  const Eigen::Matrix<double, 1, 1> R(config_.baro_noise_m * config_.baro_noise_m);
  const std::uint64_t now = status_.horizon_time_us;
  if (last_baro_fused_us_ == 0) last_baro_fused_us_ = now;
  if (fuse<1>(m.H, r, R, config_.baro_gate, &status_.baro)) {
    last_baro_fused_us_ = now;
    return true;
  }
  // Rejected for too long: the offset state is what is wrong (a locked-out barometer never
  // comes back otherwise). Re-reference it to this sample; the height states are untouched.
  if (seconds_since(last_baro_fused_us_) > config_.baro_reset_timeout_s) {
    state_.baro_bias_m += r(0);
    P_.row(kBaroBias).setZero();
    P_.col(kBaroBias).setZero();
    P_(kBaroBias, kBaroBias) = config_.baro_noise_m * config_.baro_noise_m;
    last_baro_fused_us_ = now;
    ++status_.baro_resets;
  }
  return false;
}

void Ekf::reopen_bias(int first_state, double std) {
  // Forget what the filter believed about this bias (it was confidently wrong) and give it
  // the uncertainty of a step, so the next measurements can correct it. Dropping the
  // cross-covariances and raising the diagonal keeps P positive semi-definite.
  const double var = std::max(std * std, P_.diagonal().segment<3>(first_state).maxCoeff());
  P_.middleRows<3>(first_state).setZero();
  P_.middleCols<3>(first_state).setZero();
  P_.block<3, 3>(first_state, first_state) = Eigen::Matrix3d::Identity() * var;
}

bool Ekf::fuse_mag(const MagSample& s) {
  const MagHeadingInnovation h =
      mag_heading_innovation(state_, s.field_body, earth_field_dir_ned_, config_.mag_noise,
                             config_.mag_min_horizontal_ratio);
  if (!h.valid) {
    ++status_.mag.invalid;
    return false;
  }
  const Eigen::Matrix<double, 1, 1> r(h.innovation_rad);
  const Eigen::Matrix<double, 1, 1> R(h.noise_var_rad2);
  return fuse<1>(h.H, r, R, config_.mag_gate, &status_.mag);
}

void Ekf::fuse_fake_position() {
  Eigen::Matrix<double, 3, kNumStates> H = Eigen::Matrix<double, 3, kNumStates>::Zero();
  H.block<3, 3>(0, kPos).setIdentity();
  const Vector3d r = fake_pos_ned_m_ - state_.pos_ned_m;
  const double sd = on_ground_ ? config_.fake_pos_std_on_ground_m : config_.fake_pos_std_m;
  const Matrix3d R = Matrix3d::Identity() * (sd * sd);
  // No gate: the pseudo measurement is only an information bound.
  if (fuse<3>(H, r, R, std::numeric_limits<double>::infinity(), nullptr)) {
    ++status_.fake_pos_fusions;
  }
  last_fake_pos_us_ = status_.horizon_time_us;
}

void Ekf::condition_covariance() {
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  if (!P_.allFinite()) {
    P_ = initial_covariance();
    ++status_.covariance_resets;
    return;
  }
  for (int i = 0; i < kNumStates; ++i) {
    const double v = P_(i, i);
    if (v > kBounds[i].ceiling) {
      // Scale row and column (D P D, D > 0 diagonal): keeps P positive semi-definite.
      const double s = std::sqrt(kBounds[i].ceiling / v);
      P_.row(i) *= s;
      P_.col(i) *= s;
      ++status_.covariance_fixes;
    } else if (!(v >= kBounds[i].floor)) {
      P_(i, i) = kBounds[i].floor;  // adding to the diagonal keeps P positive definite
      ++status_.covariance_fixes;
    }
  }
}

void Ekf::monitor_innovation(double nis_per_dof, double* lpf, std::uint64_t* lpf_time_us) {
  const std::uint64_t now = status_.horizon_time_us;
  const double dt_s = *lpf_time_us == 0 || now < *lpf_time_us
                          ? 0.0
                          : static_cast<double>(now - *lpf_time_us) * 1e-6;
  const double alpha = std::min(dt_s / config_.bias_adapt_tau_s, 1.0);
  *lpf += alpha * (std::min(nis_per_dof, config_.bias_adapt_nis_cap) - *lpf);
  *lpf_time_us = now;
}

void Ekf::update_bias_adaptation() {
  const EkfStatus& s = status_;
  const double gnss = std::max(s.gnss_pos.nis_lpf, s.gnss_vel.nis_lpf);
  const double mag = s.mag.nis_lpf;
  status_.innovation_nis_lpf = std::max({gnss, mag, s.baro.nis_lpf});
  // A bias step corrupts the prediction, so it shows in the GNSS innovations; one sensor
  // inconsistent alone (heading or baro, GNSS consistent) is that sensor's fault, which its
  // gate handles. Tilt errors from an accelerometer bias barely show in the heading, while a
  // gyro bias turns the attitude and the heading innovation (with its inclination coupling to
  // tilt) grows: the heading monitor tells which bias stepped. Opening both would let the
  // accelerometer bias absorb the velocity innovations of a gyro-driven tilt error.
  const double on = config_.bias_adapt_on, off = config_.bias_adapt_off;
  if (!s.bias_adapting && (gnss > on || (mag > on && gnss > off))) {
    status_.bias_adapting = true;
    ++status_.bias_adaptations;
    adapting_gyro_bias_ = mag > off;
    if (adapting_gyro_bias_) {
      reopen_bias(kGyroBias, config_.gyro_bias_step_std_radps);
    } else {
      reopen_bias(kAccelBias, config_.accel_bias_step_std_mps2);
    }
  } else if (s.bias_adapting && std::max(gnss, mag) < off) {
    status_.bias_adapting = false;
  }
}

EkfHealth Ekf::health() const {
  const EkfStatus& s = status_;
  if (!s.initialized || !s.attitude_valid || !s.velocity_valid || !s.position_valid) {
    return EkfHealth::kInvalid;
  }
  const bool rejecting = s.gnss_pos.test_ratio > 1.0 || s.gnss_vel.test_ratio > 1.0 ||
                         s.baro.test_ratio > 1.0 || s.mag.test_ratio > 1.0;
  return rejecting || s.dead_reckoning || s.accel_clipping || s.bias_adapting ? EkfHealth::kDegraded
                                                                              : EkfHealth::kOk;
}

void Ekf::update_status_flags() {
  const auto& c = config_;
  status_.time_since_gnss_s = gnss_aligned_ ? seconds_since(last_gnss_fused_us_) : kNeverS;
  const double att_sd = std::sqrt(P_.diagonal().segment<3>(kAtt).maxCoeff());
  const double vel_sd = std::sqrt(P_.diagonal().segment<3>(kVel).maxCoeff());
  const double pos_sd = std::sqrt(P_.diagonal().segment<3>(kPos).maxCoeff());
  const bool finite = output_state_.pos_ned_m.allFinite() &&
                      output_state_.vel_ned_mps.allFinite() &&
                      output_state_.att.coeffs().allFinite();
  const bool aided_recently = gnss_aligned_ && status_.time_since_gnss_s <= c.dead_reckoning_max_s;
  status_.attitude_valid = status_.initialized && finite && att_sd <= c.attitude_valid_std_rad;
  status_.velocity_valid =
      status_.attitude_valid && aided_recently && vel_sd <= c.velocity_valid_std_mps;
  status_.position_valid = status_.velocity_valid && pos_sd <= c.position_valid_std_m;
  status_.dead_reckoning = aided_recently && status_.time_since_gnss_s > c.gnss_timeout_s;
  update_bias_adaptation();
  status_.health = health();
}

void Ekf::write_output(const ImuDelta& newest) {
  output_.time_us = newest.time_us;
  output_.pos_ned_m = output_state_.pos_ned_m;
  output_.vel_ned_mps = output_state_.vel_ned_mps;
  output_.att = output_state_.att;
  output_.rate_body_radps = newest.gyro_radps - output_state_.gyro_bias_radps;
  const Vector3d f = newest.accel_mps2 - output_state_.accel_bias_mps2;
  if (!lpf_initialised_ || config_.specific_force_lpf_hz <= 0.0) {
    specific_force_lpf_ = f;
    lpf_initialised_ = true;
  } else {
    const double alpha =
        1.0 - std::exp(-2.0 * std::numbers::pi * config_.specific_force_lpf_hz * newest.dt_s);
    specific_force_lpf_ += alpha * (f - specific_force_lpf_);
  }
  output_.specific_force_body_mps2 = specific_force_lpf_;
  const StateVector sd = P_.diagonal().cwiseSqrt();
  output_.pos_std_m = sd.segment<3>(kPos);
  output_.vel_std_mps = sd.segment<3>(kVel);
  output_.att_std_rad = sd.segment<3>(kAtt);
}

void Ekf::push_gnss(const GnssSample& s) {
  if (!status_.initialized) return;  // nothing to fuse into before alignment
  if (!s.pos_ned_m.allFinite() && !s.vel_ned_mps.allFinite()) {
    ++status_.gnss_pos.invalid;
    return;
  }
  if (is_stale(s.time_us)) {
    ++status_.gnss_pos.stale;
    return;
  }
  if (!gnss_buffer_.empty() && s.time_us <= gnss_buffer_.back().time_us) {
    ++status_.gnss_pos.invalid;  // out of order or duplicate
    return;
  }
  if (!gnss_buffer_.push_back(s)) ++status_.buffer_overflows;
}

void Ekf::push_baro(const BaroSample& s) {
  if (!std::isfinite(s.height_m)) {
    ++status_.baro.invalid;
    return;
  }
  if (!status_.initialized) {
    align_baro_ = s;
    have_align_baro_ = true;
    return;
  }
  if (is_stale(s.time_us)) {
    ++status_.baro.stale;
    return;
  }
  if (!baro_buffer_.empty() && s.time_us <= baro_buffer_.back().time_us) {
    ++status_.baro.invalid;
    return;
  }
  if (!baro_buffer_.push_back(s)) ++status_.buffer_overflows;
}

void Ekf::push_mag(const MagSample& s) {
  if (!s.field_body.allFinite() || s.field_body.squaredNorm() <= 0.0) {
    ++status_.mag.invalid;
    return;
  }
  if (!status_.initialized) {
    align_mag_ = s;
    have_align_mag_ = true;
    return;
  }
  if (is_stale(s.time_us)) {
    ++status_.mag.stale;
    return;
  }
  if (!mag_buffer_.empty() && s.time_us <= mag_buffer_.back().time_us) {
    ++status_.mag.invalid;
    return;
  }
  if (!mag_buffer_.push_back(s)) ++status_.buffer_overflows;
}

}  // namespace apflight::ekf
