// SPDX-License-Identifier: BSD-3-Clause
#include "wind/wind_model.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>

namespace apflight::wind {

namespace {
constexpr double kFeetToMetres = 0.3048;
constexpr double kMinAltitudeFt = 10.0;  // MIL-F-8785C low-altitude model range
constexpr double kMaxAltitudeFt = 1000.0;
constexpr double kSqrt3 = 1.7320508075688772;
}  // namespace

Eigen::Vector3d discrete_gust_ned_mps(const GustConfig& gust, double t_s) {
  if (!std::isfinite(t_s) || !(gust.duration_s > 0.0)) return Eigen::Vector3d::Zero();
  const double tau = t_s - gust.start_time_s;
  if (tau < 0.0 || tau > gust.duration_s) return Eigen::Vector3d::Zero();
  const double shape = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * tau / gust.duration_s));
  return shape * gust.amplitude_ned_mps;
}

DrydenScales mil_f_8785c_low_altitude(double wind_speed_at_6m_mps, double altitude_m) {
  const double h_ft = std::isfinite(altitude_m)
                          ? std::clamp(altitude_m / kFeetToMetres, kMinAltitudeFt, kMaxAltitudeFt)
                          : kMinAltitudeFt;
  const double w20 = std::isfinite(wind_speed_at_6m_mps) ? std::abs(wind_speed_at_6m_mps) : 0.0;
  const double base = 0.177 + 0.000823 * h_ft;
  const double sigma_w = 0.1 * w20;
  const double base_pow_04 = std::pow(base, 0.4);
  const double sigma_uv = sigma_w / base_pow_04;
  const double length_uv_ft = h_ft / (base_pow_04 * base_pow_04 * base_pow_04);  // base^1.2
  DrydenScales s;
  s.sigma_uvw_mps = Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w);
  s.length_uvw_m = kFeetToMetres * Eigen::Vector3d(length_uv_ft, length_uv_ft, h_ft);
  return s;
}

bool WindModel::validate(const WindConfig& config, std::string* error) {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!config.constant_ned_mps.allFinite()) return fail("wind: constant_ned_mps not finite");
  for (std::size_t i = 0; i < config.gusts.size(); ++i) {
    const GustConfig& g = config.gusts[i];
    if (!std::isfinite(g.start_time_s) || !std::isfinite(g.duration_s) ||
        !g.amplitude_ned_mps.allFinite() || g.duration_s <= 0.0) {
      return fail("wind: gust " + std::to_string(i) + " needs finite values and duration_s > 0");
    }
  }
  const TurbulenceConfig& t = config.turbulence;
  if (!std::isfinite(t.wind_speed_at_6m_mps) || t.wind_speed_at_6m_mps < 0.0) {
    return fail("wind: turbulence wind_speed_at_6m_mps must be finite and >= 0");
  }
  if (!t.sigma_uvw_mps.allFinite() || t.sigma_uvw_mps.minCoeff() < 0.0) {
    return fail("wind: turbulence sigma_uvw_mps must be finite and >= 0");
  }
  if (!t.length_uvw_m.allFinite() || t.length_uvw_m.minCoeff() <= 0.0) {
    return fail("wind: turbulence length_uvw_m must be finite and > 0");
  }
  if (!std::isfinite(t.min_airspeed_mps) || t.min_airspeed_mps <= 0.0) {
    return fail("wind: turbulence min_airspeed_mps must be finite and > 0");
  }
  return true;
}

WindModel::WindModel(const WindConfig& config) : config_(config) {
  const Eigen::Vector3d horizontal(config_.constant_ned_mps.x(), config_.constant_ned_mps.y(), 0.0);
  const double speed = horizontal.norm();
  axis_u_ned_ = speed > 1e-9 ? Eigen::Vector3d(horizontal / speed) : Eigen::Vector3d::UnitX();
  axis_v_ned_ = Eigen::Vector3d(-axis_u_ned_.y(), axis_u_ned_.x(), 0.0);  // 90 deg to the right
  reset();
}

void WindModel::reset() {
  time_s_ = 0.0;
  rng_.seed(config_.turbulence.seed);
  has_spare_ = false;
  spare_ = 0.0;
  state_u_ = 0.0;
  state_v_.setZero();
  state_w_.setZero();
  turbulence_uvw_mps_.setZero();
  if (config_.turbulence.enabled) {
    // Start from the stationary distribution (unit covariance), not from calm air.
    state_u_ = gaussian();
    for (Eigen::Vector2d* x : {&state_v_, &state_w_}) {
      const double x1 = gaussian();
      *x = Eigen::Vector2d(x1, gaussian());
    }
  }
  current_ned_mps_ = config_.constant_ned_mps;
  for (const GustConfig& g : config_.gusts) current_ned_mps_ += discrete_gust_ned_mps(g, 0.0);
}

double WindModel::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Uniforms in (0, 1] and [0, 1) from the top 53 bits of the 64-bit output.
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(rng_() >> 11) * kScale;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Eigen::Vector3d WindModel::turbulence_ned(const Eigen::Vector3d& uvw) const {
  return uvw.x() * axis_u_ned_ + uvw.y() * axis_v_ned_ - uvw.z() * Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d WindModel::step(double dt_s, double altitude_m, double airspeed_mps) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) return current_ned_mps_;
  time_s_ += dt_s;

  Eigen::Vector3d wind = config_.constant_ned_mps;
  for (const GustConfig& g : config_.gusts) wind += discrete_gust_ned_mps(g, time_s_);

  const TurbulenceConfig& t = config_.turbulence;
  if (t.enabled) {
    const DrydenScales scales = t.scales == TurbulenceConfig::Scales::kFixed
                                    ? DrydenScales{t.sigma_uvw_mps, t.length_uvw_m}
                                    : mil_f_8785c_low_altitude(t.wind_speed_at_6m_mps, altitude_m);
    const double speed = std::isfinite(airspeed_mps) ? std::max(airspeed_mps, t.min_airspeed_mps)
                                                     : t.min_airspeed_mps;
    const double travel_m = speed * dt_s;

    const DrydenStep1 su = dryden_step_first_order(travel_m / scales.length_uvw_m.x());
    state_u_ = su.phi * state_u_ + su.noise_gain * gaussian();

    auto advance = [this](Eigen::Vector2d& x, const DrydenStep2& s) {
      const double n1 = gaussian();
      const double n2 = gaussian();
      const Eigen::Vector2d next(
          s.phi[0] * x.x() + s.phi[1] * x.y() + s.noise_gain[0] * n1,
          s.phi[2] * x.x() + s.phi[3] * x.y() + s.noise_gain[2] * n1 + s.noise_gain[3] * n2);
      x = next;
    };
    advance(state_v_, dryden_step_second_order(travel_m / scales.length_uvw_m.y()));
    advance(state_w_, dryden_step_second_order(travel_m / scales.length_uvw_m.z()));

    turbulence_uvw_mps_ =
        Eigen::Vector3d(scales.sigma_uvw_mps.x() * state_u_,
                        scales.sigma_uvw_mps.y() * 0.5 * (state_v_.x() + kSqrt3 * state_v_.y()),
                        scales.sigma_uvw_mps.z() * 0.5 * (state_w_.x() + kSqrt3 * state_w_.y()));
    wind += turbulence_ned(turbulence_uvw_mps_);
  }
  current_ned_mps_ = wind;
  return wind;
}

}  // namespace apflight::wind
