// SPDX-License-Identifier: BSD-3-Clause
#include "truth_sim.hpp"

#include <cmath>
#include <numbers>

namespace apflight::ekf::test {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

// Scalar function of time with its first two derivatives.
struct Jet {
  double f = 0.0, d1 = 0.0, d2 = 0.0;
};
Jet operator-(Jet a, Jet b) {
  return {a.f - b.f, a.d1 - b.d1, a.d2 - b.d2};
}
Jet operator*(double s, Jet a) {
  return {s * a.f, s * a.d1, s * a.d2};
}
Jet operator*(Jet a, Jet b) {
  return {a.f * b.f, a.d1 * b.f + a.f * b.d1, a.d2 * b.f + 2.0 * a.d1 * b.d1 + a.f * b.d2};
}
Jet sin(Jet a) {
  return {std::sin(a.f), std::cos(a.f) * a.d1, -std::sin(a.f) * a.d1 * a.d1 + std::cos(a.f) * a.d2};
}
Jet cos(Jet a) {
  return {std::cos(a.f), -std::sin(a.f) * a.d1,
          -std::cos(a.f) * a.d1 * a.d1 - std::sin(a.f) * a.d2};
}
Jet linear(double t, double t0, double period) {
  return {(t - t0) / period, 1.0 / period, 0.0};
}

// Quintic smoothstep S(tau) of tau = (t - t0) / T, 0 before, 1 after.
Jet smoothstep(double t, double t0, double T) {
  const double u = (t - t0) / T;
  if (u <= 0.0) return {};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const double u2 = u * u;
  return {u2 * u * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2) / T,
          60.0 * u * (1.0 - 3.0 * u + 2.0 * u2) / (T * T)};
}
// Integral over time of smoothstep (value, d1 = smoothstep, d2 = its derivative).
Jet smoothstepIntegral(double t, double t0, double T) {
  const double u = (t - t0) / T;
  const Jet s = smoothstep(t, t0, T);
  double F = 0.0;
  if (u >= 1.0) {
    F = T * (0.5 + (u - 1.0));
  } else if (u > 0.0) {
    const double u4 = u * u * u * u;
    F = T * u4 * (2.5 - 3.0 * u + u * u);
  }
  return {F, s.f, s.d1};
}

constexpr double kSpeedUpStart = 5.0, kSlowDownStart = 55.0, kRamp = 6.0;

}  // namespace

TruthPoint Trajectory::at(double t) const {
  const double V = cruise_speed_mps;
  const Jet speed =
      V * (smoothstep(t, kSpeedUpStart, kRamp) - smoothstep(t, kSlowDownStart, kRamp));
  const Jet phi = (V / radius_m) * (smoothstepIntegral(t, kSpeedUpStart, kRamp) -
                                    smoothstepIntegral(t, kSlowDownStart, kRamp));
  const Jet x = radius_m * cos(phi);
  const Jet y = radius_m * sin(phi);
  const Jet osc = sin((2.0 * std::numbers::pi) * linear(t, 8.0, 15.0));
  const Jet z = (-10.0) * smoothstep(t, 3.0, 4.0) - 1.5 * (smoothstep(t, 8.0, 4.0) * osc);

  TruthPoint p;
  p.t_s = t;
  p.pos_ned_m = Vector3d(x.f, y.f, z.f);
  p.vel_ned_mps = Vector3d(x.d1, y.d1, z.d1);
  p.acc_ned_mps2 = Vector3d(x.d2, y.d2, z.d2);

  // Tail-sitter attitude: thrust axis pitched from up towards the flight direction with
  // speed, right wing horizontal towards the circle centre, then banked into the turn.
  const Vector3d tangent(-std::sin(phi.f), std::cos(phi.f), 0.0);
  const Vector3d up(0.0, 0.0, -1.0);
  const double theta = pitch_over_rad * speed.f / V;
  const Vector3d xb = std::cos(theta) * up + std::sin(theta) * tangent;
  const Vector3d yb = Vector3d(0.0, 0.0, 1.0).cross(tangent);
  Matrix3d R0;
  R0 << xb, yb, xb.cross(yb);
  const double bank = std::atan(speed.f * speed.f / (radius_m * gravity_mps2)) * std::sin(theta);
  p.att = Quaterniond(R0) * Quaterniond(Eigen::AngleAxisd(bank, Vector3d::UnitX()));
  p.att.normalize();
  return p;
}

Vector3d Trajectory::meanRate(double t0, double t1) const {
  return quat_log(at(t0).att.conjugate() * at(t1).att) / (t1 - t0);
}

Vector3d Trajectory::specificForceBody(double t) const {
  const TruthPoint p = at(t);
  return p.att.conjugate() * (p.acc_ned_mps2 - Vector3d(0.0, 0.0, gravity_mps2));
}

EkfConfig matchedEkfConfig(const SimConfig& s) {
  EkfConfig c;
  c.gyro_noise_radps_rthz = s.gyro_noise_radps_rthz;
  c.accel_noise_mps2_rthz = s.accel_noise_mps2_rthz;
  c.gyro_bias_rw_radps2_rthz = s.gyro_bias_rw_radps2_rthz;
  c.accel_bias_rw_mps3_rthz = s.accel_bias_rw_mps3_rthz;
  c.baro_bias_rw_mps_rthz = s.baro_bias_rw_mps_rthz;
  c.baro_noise_m = s.baro_noise_m;
  c.mag_noise = s.mag_noise_gauss;
  c.mag_declination_rad = s.mag_declination_rad;
  c.mag_inclination_rad = s.mag_inclination_rad;
  c.gnss_antenna_pos_body_m = s.gnss_lever_body_m;
  c.imu_dt_nominal_s = 1.0 / s.imu_rate_hz;
  return c;
}

Scenario::Scenario(const SimConfig& config) : config_(config), rng_(config.seed) {
  gyro_bias_ = config_.gyro_bias_init_std_radps * gauss3();
  accel_bias_ = config_.accel_bias_init_std_mps2 * gauss3();
  baro_bias_m_ = config_.baro_bias_init_m;
  earth_field_ = config_.mag_field_gauss *
                 earth_field_direction(config_.mag_declination_rad, config_.mag_inclination_rad);
  truth_now_ = traj_.at(0.0);
}

bool Scenario::step(Ekf& ekf) {
  const double dt = 1.0 / config_.imu_rate_hz;
  const double t0 = static_cast<double>(k_) * dt;
  ++k_;
  const double t = static_cast<double>(k_) * dt;
  const auto us = [](double seconds) {
    return static_cast<std::uint64_t>(std::llround(seconds * 1e6));
  };

  // GNSS: generated at the time of validity, delivered after the latency.
  while (static_cast<double>(next_gnss_) / config_.gnss_rate_hz <= t) {
    const double tg = static_cast<double>(next_gnss_) / config_.gnss_rate_hz;
    ++next_gnss_;
    if (tg >= config_.gnss_outage_start_s && tg < config_.gnss_outage_end_s) continue;
    const TruthPoint p = traj_.at(tg);
    const Vector3d rate = traj_.meanRate(tg - 1e-4, tg + 1e-4);
    GnssSample g;
    g.time_us = us(tg);
    g.pos_ned_m =
        p.pos_ned_m + p.att * config_.gnss_lever_body_m + config_.gnss_pos_std_m * gauss3();
    g.vel_ned_mps = p.vel_ned_mps + p.att * rate.cross(config_.gnss_lever_body_m) +
                    config_.gnss_vel_std_mps * gauss3();
    g.pos_std_m = Vector3d::Constant(config_.gnss_pos_std_m);
    g.vel_std_mps = Vector3d::Constant(config_.gnss_vel_std_mps);
    if (!spike_done_ && config_.gnss_spike_time_s >= 0.0 &&
        std::abs(tg - config_.gnss_spike_time_s) < 0.5 / config_.gnss_rate_hz) {
      g.pos_ned_m += config_.gnss_spike_m;
      spike_done_ = true;
    }
    const double arrival = tg + config_.gnss_latency_s;
    if (config_.gnss_stamp_at_arrival) g.time_us = us(arrival);
    gnss_in_flight_.emplace_back(arrival, g);
  }
  while (!gnss_in_flight_.empty() && gnss_in_flight_.front().first <= t + 1e-9) {
    ekf.push_gnss(gnss_in_flight_.front().second);
    gnss_in_flight_.pop_front();
    ++gnss_delivered_;
  }

  while (static_cast<double>(next_baro_) / config_.baro_rate_hz <= t) {
    const double tb = static_cast<double>(next_baro_) / config_.baro_rate_hz;
    ++next_baro_;
    BaroSample b;
    b.time_us = us(tb);
    if (!baro_step_done_ && config_.baro_step_time_s >= 0.0 && tb >= config_.baro_step_time_s) {
      baro_bias_m_ += config_.baro_step_m;
      baro_step_done_ = true;
    }
    b.height_m = -traj_.at(tb).pos_ned_m.z() + baro_bias_m_ + config_.baro_noise_m * gauss();
    ekf.push_baro(b);
  }
  while (static_cast<double>(next_mag_) / config_.mag_rate_hz <= t) {
    const double tm = static_cast<double>(next_mag_) / config_.mag_rate_hz;
    ++next_mag_;
    MagSample m;
    m.time_us = us(tm);
    m.field_body = traj_.at(tm).att.conjugate() * earth_field_ + config_.mag_noise_gauss * gauss3();
    ekf.push_mag(m);
  }

  // Bias random walks, then the IMU sample (interval mean + bias + white noise).
  gyro_bias_ += config_.gyro_bias_rw_radps2_rthz * std::sqrt(dt) * gauss3();
  accel_bias_ += config_.accel_bias_rw_mps3_rthz * std::sqrt(dt) * gauss3();
  baro_bias_m_ += config_.baro_bias_rw_mps_rthz * std::sqrt(dt) * gauss();
  if (!imu_bias_step_done_ && config_.imu_bias_step_time_s >= 0.0 &&
      t >= config_.imu_bias_step_time_s) {
    gyro_bias_ += config_.gyro_bias_step_radps;
    accel_bias_ += config_.accel_bias_step_mps2;
    imu_bias_step_done_ = true;
  }
  ImuSample imu;
  imu.time_us = us(t);
  imu.gyro_radps = traj_.meanRate(t0, t) + gyro_bias_ +
                   (config_.gyro_noise_radps_rthz / std::sqrt(dt)) * gauss3();
  imu.accel_mps2 = (traj_.specificForceBody(t0) + 4.0 * traj_.specificForceBody(0.5 * (t0 + t)) +
                    traj_.specificForceBody(t)) /
                       6.0 +
                   accel_bias_ + (config_.accel_noise_mps2_rthz / std::sqrt(dt)) * gauss3();
  if (config_.imu_nan_time_s > t0 && config_.imu_nan_time_s <= t) {
    imu.gyro_radps.x() = std::numeric_limits<double>::quiet_NaN();
  }
  ekf.update(imu);
  truth_now_ = traj_.at(t);
  return t < config_.duration_s;
}

double attitudeErrorRad(const Quaterniond& a, const Quaterniond& b) {
  return quat_log(a.conjugate() * b).norm();
}

}  // namespace apflight::ekf::test
