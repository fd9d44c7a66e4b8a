// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Tracking, estimation and computation metrics of one SITL flight (metrics.json).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "trajectory/flight_phases.hpp"

namespace apflight::sitl_app {

// Mean, spread, RMS and range of a signal (for an error norm: RMSE and MaxAE). All zero when
// empty.
struct SampleStats {
  long n = 0;
  double sum = 0.0;
  double sum_sq = 0.0;
  double min = 0.0;
  double max = 0.0;
  void add(double x) {
    min = n ? std::min(min, x) : x;
    max = n ? std::max(max, x) : x;
    sum += x;
    sum_sq += x * x;
    ++n;
  }
  double mean() const { return n ? sum / static_cast<double>(n) : 0.0; }
  double rms() const { return n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
  double stddev() const {
    return n ? std::sqrt(std::max(0.0, sum_sq / static_cast<double>(n) - mean() * mean())) : 0.0;
  }
};

class FlightMetrics {
 public:
  // Phases of the flown trajectory (trajectory/flight_phases.hpp, one definition for the
  // planner metrics, the MPC's reference phase and these metrics).
  void set_phases(const trajectory::FlightPhaseTimes& phases, double total_s);

  void add_tracking(double t_traj_s, const Eigen::Vector3d& p_true, const Eigen::Vector3d& p_ref,
                    double beta_rad, double alpha_rad, double airspeed_mps, double speed_mps);
  void add_estimator(const Eigen::Vector3d& p_est, const Eigen::Vector3d& p_true,
                     const Eigen::Vector3d& v_est, const Eigen::Vector3d& v_true,
                     const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_true);
  // The onboard wind estimate against the plant's mean wind (turbulence and gusts excluded),
  // sampled with the tracking; velocity_ned_mps turns the heading counter of level flight.
  void add_wind_estimate(double t_traj_s, const Eigen::Vector3d& estimate_ned_mps, bool valid,
                         const Eigen::Vector3d& mean_wind_ned_mps,
                         const Eigen::Vector3d& velocity_ned_mps);
  void add_mpc_timing(double total_us) { mpc_us_.push_back(total_us); }
  void add_mpc_status(int status) { ++mpc_status_[status]; }
  void mark_crash(const std::string& reason);
  bool crashed() const { return crashed_; }
  const std::string& crash_reason() const { return crash_reason_; }
  const SampleStats& whole() const { return whole_; }
  double last_error_m() const { return last_error_m_; }

  nlohmann::json to_json() const;

 private:
  trajectory::FlightPhaseTimes phases_;
  double total_s_ = 0.0;
  SampleStats whole_;
  std::array<SampleStats, 3> phase_{};
  double max_sideslip_level_deg_ = 0.0;
  // Angle of attack in level flight (airspeed > 3 m/s): its spread shows a pitch oscillation
  // that the position errors can hide (an airframe whose normal force is flat in alpha).
  SampleStats alpha_level_deg_;
  double peak_speed_mps_ = 0.0;
  double last_error_m_ = 0.0;
  SampleStats est_pos_, est_vel_, est_att_deg_;
  // Wind estimate: horizontal error in level flight once the ground track has turned a full
  // 360 deg (heading_swept_rad_), the first time it was valid, and the time after which it
  // stayed within kWindConvergedMps until the end of level flight.
  static constexpr double kWindConvergedMps = 0.5;
  SampleStats wind_error_after_turn_, wind_error_level_;
  double heading_swept_rad_ = 0.0;
  double last_heading_rad_ = std::nan("");
  double wind_valid_s_ = -1.0;
  double wind_converged_s_ = -1.0;  // -1: not (yet) within the bound
  double wind_last_level_s_ = -1.0;
  std::vector<double> mpc_us_;
  std::map<int, long> mpc_status_;
  bool crashed_ = false;
  std::string crash_reason_;
};

}  // namespace apflight::sitl_app
