// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/flight_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::sitl_app {

void FlightMetrics::set_phases(const trajectory::FlightPhaseTimes& phases, double total_s) {
  phases_ = phases;
  total_s_ = total_s;
}

void FlightMetrics::add_tracking(double t_traj_s, const Eigen::Vector3d& p_true,
                                 const Eigen::Vector3d& p_ref, double beta_rad, double alpha_rad,
                                 double airspeed_mps, double speed_mps) {
  const double e = (p_true - p_ref).norm();
  last_error_m_ = e;
  whole_.add(e);
  using trajectory::FlightPhase;
  const FlightPhase ph = trajectory::flight_phase_at(phases_, total_s_, t_traj_s);
  // hover (a trajectory that never moves) counts as level flight
  const int idx = ph == FlightPhase::kForwardTransition    ? 0
                  : ph == FlightPhase::kBackwardTransition ? 2
                                                           : 1;
  phase_[idx].add(e);
  if (idx == 1 && airspeed_mps > 3.0) {
    max_sideslip_level_deg_ = std::max(max_sideslip_level_deg_, std::fabs(beta_rad) * 180.0 / M_PI);
    const double alpha_deg = alpha_rad * 180.0 / M_PI;
    if (std::isfinite(alpha_deg)) alpha_level_deg_.add(alpha_deg);
  }
  peak_speed_mps_ = std::max(peak_speed_mps_, speed_mps);
}

void FlightMetrics::add_estimator(const Eigen::Vector3d& p_est, const Eigen::Vector3d& p_true,
                                  const Eigen::Vector3d& v_est, const Eigen::Vector3d& v_true,
                                  const Eigen::Quaterniond& q_est,
                                  const Eigen::Quaterniond& q_true) {
  est_pos_.add((p_est - p_true).norm());
  est_vel_.add((v_est - v_true).norm());
  est_att_deg_.add(q_est.angularDistance(q_true) * 180.0 / M_PI);
}

void FlightMetrics::add_wind_estimate(double t_traj_s, const Eigen::Vector3d& estimate_ned_mps,
                                      bool valid, const Eigen::Vector3d& mean_wind_ned_mps,
                                      const Eigen::Vector3d& velocity_ned_mps) {
  if (valid && wind_valid_s_ < 0.0) wind_valid_s_ = t_traj_s;
  if (trajectory::flight_phase_at(phases_, total_s_, t_traj_s) != trajectory::FlightPhase::kLevel)
    return;
  const double error = (estimate_ned_mps - mean_wind_ned_mps).head<2>().norm();
  const bool within = valid && error <= kWindConvergedMps;
  if (!within) wind_converged_s_ = -1.0;
  if (within && wind_converged_s_ < 0.0) wind_converged_s_ = t_traj_s;
  wind_last_level_s_ = t_traj_s;
  wind_error_level_.add(error);
  if (velocity_ned_mps.head<2>().norm() > 1.0) {
    const double heading = std::atan2(velocity_ned_mps.y(), velocity_ned_mps.x());
    if (std::isfinite(last_heading_rad_))
      heading_swept_rad_ += std::fabs(std::remainder(heading - last_heading_rad_, 2.0 * M_PI));
    last_heading_rad_ = heading;
  }
  if (heading_swept_rad_ >= 2.0 * M_PI) wind_error_after_turn_.add(error);
}

void FlightMetrics::mark_crash(const std::string& reason) {
  if (!crashed_) crash_reason_ = reason;
  crashed_ = true;
}

namespace {
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}
}  // namespace

nlohmann::json FlightMetrics::to_json() const {
  using nlohmann::json;
  json j;
  j["crashed"] = crashed_;
  if (crashed_) j["crash_reason"] = crash_reason_;
  j["rmse_m"] = whole_.rms();
  j["maxae_m"] = whole_.max;
  j["max_sideslip_deg"] = max_sideslip_level_deg_;
  j["peak_speed_mps"] = peak_speed_mps_;
  const char* names[3] = {"forward_transition", "level", "backward_transition"};
  for (int i = 0; i < 3; ++i) {
    j["phases"][names[i]] = {
        {"rmse_m", phase_[i].rms()}, {"maxae_m", phase_[i].max}, {"samples", phase_[i].n}};
  }
  j["phases"]["level"]["alpha_deg"] = {{"mean", alpha_level_deg_.mean()},
                                       {"std", alpha_level_deg_.stddev()},
                                       {"min", alpha_level_deg_.min},
                                       {"max", alpha_level_deg_.max}};
  j["phases"]["forward_transition"]["end_s"] = phases_.forward_end_s;
  j["phases"]["backward_transition"]["start_s"] = phases_.backward_start_s;
  j["mpc_solve_us"] = {
      {"median", quantile(mpc_us_, 0.5)},
      {"p99", quantile(mpc_us_, 0.99)},
      {"max", mpc_us_.empty() ? 0.0 : *std::max_element(mpc_us_.begin(), mpc_us_.end())},
      {"samples", mpc_us_.size()}};
  long failures = 0;
  json counts = json::object();
  for (const auto& [status, n] : mpc_status_) {
    counts[std::to_string(status)] = n;
    if (status == 2) failures += n;  // msg::MpcStatus::STATUS_FAILED
  }
  j["mpc_status_counts"] = counts;
  j["mpc_failures"] = failures;
  const bool full_turn = wind_error_after_turn_.n > 0;
  j["wind_estimate"] = {
      {"rms_error_mps", full_turn ? wind_error_after_turn_.rms() : wind_error_level_.rms()},
      {"max_error_mps", full_turn ? wind_error_after_turn_.max : wind_error_level_.max},
      {"after_full_turn", full_turn},
      {"level_rms_error_mps", wind_error_level_.rms()},
      {"valid_s", wind_valid_s_},
      {"converged_s", wind_converged_s_}};
  j["estimator"] = {{"pos_rms_m", est_pos_.rms()},
                    {"vel_rms_mps", est_vel_.rms()},
                    {"att_rms_deg", est_att_deg_.rms()},
                    {"pos_max_m", est_pos_.max}};
  return j;
}

}  // namespace apflight::sitl_app
