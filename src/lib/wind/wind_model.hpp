// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Wind for the SITL plant: constant wind + discrete 1-cosine gusts + Dryden turbulence.
// All vectors NED, m/s. step() is allocation-free and deterministic for a seed.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "wind/dryden.hpp"

namespace apflight::wind {

// 1-cosine discrete gust: w(t) = A / 2 (1 - cos(2 pi (t - t0) / T)) for t0 <= t <= t0 + T.
struct GustConfig {
  double start_time_s = 0.0;                                    // t0
  double duration_s = 1.0;                                      // T > 0
  Eigen::Vector3d amplitude_ned_mps = Eigen::Vector3d::Zero();  // A (peak at t0 + T / 2)
};

// Dryden turbulence. Axes: u along the horizontal mean wind (north when the constant wind has
// no horizontal part), v horizontal to its right, w vertical (up; NED down = -w).
struct TurbulenceConfig {
  bool enabled = false;
  enum class Scales {
    // MIL-F-8785C low altitude (h in ft, clamped to [10, 1000] ft):
    //   sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
    //   L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2.
    kMilF8785cLowAltitude,
    kFixed,  // sigma_uvw_mps, length_uvw_m as given
  };
  Scales scales = Scales::kMilF8785cLowAltitude;
  double wind_speed_at_6m_mps = 7.7;  // W20; MIL-F-8785C: 7.7 light, 15.4 moderate, 23.1 severe
  Eigen::Vector3d sigma_uvw_mps{1.0, 1.0, 0.7};      // kFixed only
  Eigen::Vector3d length_uvw_m{200.0, 200.0, 50.0};  // kFixed only, > 0
  // Taylor's hypothesis needs air moving past the vehicle; in hover V would freeze the field.
  double min_airspeed_mps = 1.0;
  std::uint64_t seed = 1;
};

struct WindConfig {
  Eigen::Vector3d constant_ned_mps = Eigen::Vector3d::Zero();
  std::vector<GustConfig> gusts;  // summed; copied at construction
  TurbulenceConfig turbulence;
};

// The gust's contribution at time t_s (0 outside [t0, t0 + T] and for T <= 0 / non-finite t).
Eigen::Vector3d discrete_gust_ned_mps(const GustConfig& gust, double t_s);

// Turbulence intensities and length scales of the low-altitude model at altitude_m.
struct DrydenScales {
  Eigen::Vector3d sigma_uvw_mps;
  Eigen::Vector3d length_uvw_m;
};
DrydenScales mil_f_8785c_low_altitude(double wind_speed_at_6m_mps, double altitude_m);

class WindModel {
 public:
  // Invalid configurations (non-finite values, gust duration <= 0, length scale <= 0, negative
  // intensity) are reported by validate(); the constructor assumes a valid one.
  explicit WindModel(const WindConfig& config);
  static bool validate(const WindConfig& config, std::string* error);

  // Advances time by dt_s and returns the wind at the new time. altitude_m (above ground) and
  // airspeed_mps set the turbulence scales of this step. dt_s <= 0 or non-finite: no advance,
  // the current wind is returned; non-finite altitude/airspeed use the lower clamps.
  Eigen::Vector3d step(double dt_s, double altitude_m, double airspeed_mps);

  // Wind at the current time without advancing.
  Eigen::Vector3d current_ned_mps() const { return current_ned_mps_; }
  double time_s() const { return time_s_; }
  // Turbulence part only, in (u, v, w) axes (see TurbulenceConfig).
  Eigen::Vector3d turbulence_uvw_mps() const { return turbulence_uvw_mps_; }

  // Back to t = 0 with the generator re-seeded: the same sequence again.
  void reset();

 private:
  double gaussian();
  Eigen::Vector3d turbulence_ned(const Eigen::Vector3d& uvw) const;

  WindConfig config_;
  Eigen::Vector3d axis_u_ned_;  // horizontal unit vectors of the turbulence axes
  Eigen::Vector3d axis_v_ned_;
  double time_s_ = 0.0;
  Eigen::Vector3d current_ned_mps_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d turbulence_uvw_mps_ = Eigen::Vector3d::Zero();
  // Unit-covariance filter states: u (1), v (2), w (2).
  double state_u_ = 0.0;
  Eigen::Vector2d state_v_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d state_w_ = Eigen::Vector2d::Zero();
  std::mt19937_64 rng_;
  // Box-Muller gives pairs; the second is kept for the next call. Written here rather than
  // std::normal_distribution so the sequence for a seed is the same with every standard library.
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace apflight::wind
