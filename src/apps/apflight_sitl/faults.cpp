// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/faults.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "apflight/msg/vehicle_command.hpp"
#include "apflight_sitl/flight_operator.hpp"
#include "bus/field_vector.hpp"
#include "commander/commander.hpp"
#include "constants/constants.hpp"
#include "ekf/ekf_config.hpp"
#include "ekf/ekf_models.hpp"
#include "param/param.hpp"
#include "wind/wind_model.hpp"

namespace apflight::sitl_app {

namespace {

constexpr double kRecoveredErrorM = 0.15;
constexpr double kWatchAfterS = 2.0;
constexpr double kGustDurationS = 2.0;
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kDriftRampS = 10.0;          // gnss_drift reaches its offset in this time
constexpr double kRtkFloatStdM = 0.5;         // gnss_degrade position noise and accuracy
constexpr double kBaroWatchS = 10.0;          // baro_step: the response is watched this long
constexpr double kMagDisturbS = 5.0;          // mag_disturb lasts this long
constexpr double kVibrationS = 5.0;           // imu_clip lasts this long
constexpr double kHeadingRecoveredDeg = 3.0;  // mag_disturb: heading error 2 s after the end

struct KindName {
  FaultKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {
    {FaultKind::kGnssOutage, "gnss_outage"},
    {FaultKind::kGnssSpike, "gnss_spike"},
    {FaultKind::kGyroBias, "gyro_bias"},
    {FaultKind::kAccelBias, "accel_bias"},
    {FaultKind::kGyroSpike, "gyro_spike"},
    {FaultKind::kMotorEfficiency, "motor_eff"},
    {FaultKind::kGust, "gust"},
    {FaultKind::kMpcFail, "mpc_fail"},
    {FaultKind::kMpcOverrun, "mpc_overrun"},
    {FaultKind::kLinkLoss, "link_loss"},
    {FaultKind::kPitotStuck, "pitot_stuck"},
    {FaultKind::kPitotBlocked, "pitot_blocked"},
    {FaultKind::kPitotNan, "pitot_nan"},
    {FaultKind::kGnssDrift, "gnss_drift"},
    {FaultKind::kGnssDegrade, "gnss_degrade"},
    {FaultKind::kBaroStep, "baro_step"},
    {FaultKind::kMagDisturb, "mag_disturb"},
    {FaultKind::kImuClip, "imu_clip"},
};

bool is_pitot(FaultKind k) {
  return k == FaultKind::kPitotStuck || k == FaultKind::kPitotBlocked || k == FaultKind::kPitotNan;
}

sitl::sensors::AirspeedFault pitot_fault(FaultKind k) {
  switch (k) {
    case FaultKind::kPitotStuck: return sitl::sensors::AirspeedFault::kStuck;
    case FaultKind::kPitotBlocked: return sitl::sensors::AirspeedFault::kBlocked;
    case FaultKind::kPitotNan: return sitl::sensors::AirspeedFault::kNotFinite;
    default: return sitl::sensors::AirspeedFault::kNone;
  }
}

bool is_gnss(FaultKind k) {
  return k == FaultKind::kGnssOutage || k == FaultKind::kGnssSpike || k == FaultKind::kGnssDrift ||
         k == FaultKind::kGnssDegrade;
}

bool is_imu_bias(FaultKind k) {
  return k == FaultKind::kGyroBias || k == FaultKind::kAccelBias;
}

bool is_sensor(FaultKind k) {
  return k == FaultKind::kBaroStep || k == FaultKind::kMagDisturb || k == FaultKind::kImuClip;
}

// Seconds the fault lasts (0: an event at at_s).
double duration_s(const Fault& f) {
  const double mpc_period_s = 1.0 / param::get(param::Id::MPC_RATE_HZ);
  switch (f.kind) {
    case FaultKind::kGnssOutage:
    case FaultKind::kLinkLoss:
    case FaultKind::kPitotStuck:
    case FaultKind::kPitotBlocked:
    case FaultKind::kPitotNan:
    case FaultKind::kGnssDegrade: return f.arg;
    case FaultKind::kGust: return kGustDurationS;
    case FaultKind::kGnssDrift: return kDriftRampS;
    case FaultKind::kBaroStep: return kBaroWatchS;
    case FaultKind::kMagDisturb: return kMagDisturbS;
    case FaultKind::kImuClip: return kVibrationS;
    case FaultKind::kMpcFail:
    case FaultKind::kMpcOverrun: return f.arg * mpc_period_s;
    default: return 0.0;
  }
}

bool failsafe_reason(uint8_t reason) {
  using R = commander::TransitionReason;
  switch (static_cast<R>(reason)) {
    case R::kEstimatorInvalid:
    case R::kDeadReckoning:
    case R::kDeadReckoningTimeout:
    case R::kMpcFailure:
    case R::kMpcStale:
    case R::kMpcFailureTimeout:
    case R::kOffboardLinkLost: return true;
    default: return false;
  }
}

}  // namespace

const char* to_string(FaultKind k) {
  for (const KindName& n : kKinds) {
    if (n.kind == k) return n.name;
  }
  return "?";
}

const char* to_string(SafeAction a) {
  switch (a) {
    case SafeAction::kContinue: return "continue";
    case SafeAction::kHold: return "hold";
    case SafeAction::kLand: return "land";
  }
  return "?";
}

bool needs_failure_injection(FaultKind k) {
  return k == FaultKind::kMpcFail || k == FaultKind::kMpcOverrun;
}

bool parse_fault(const std::string& spec, Fault* f, std::string* error) {
  const auto at = spec.find('@');
  const auto colon = spec.find(':', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || colon == std::string::npos) {
    *error = "--fault expects KIND@T:ARG, e.g. gnss_outage@6:5 or mpc_fail@10:5";
    return false;
  }
  const std::string kind = spec.substr(0, at);
  bool known = false;
  std::string names;
  for (const KindName& n : kKinds) {
    names += names.empty() ? n.name : std::string(", ") + n.name;
    if (kind == n.name) {
      f->kind = n.kind;
      known = true;
    }
  }
  if (!known) {
    *error = "unknown fault '" + kind + "' (" + names + ")";
    return false;
  }
  char* end = nullptr;
  const std::string t = spec.substr(at + 1, colon - at - 1);
  const std::string a = spec.substr(colon + 1);
  f->at_s = std::strtod(t.c_str(), &end);
  const bool t_ok = end != t.c_str() && *end == '\0';
  f->arg = std::strtod(a.c_str(), &end);
  const bool a_ok = end != a.c_str() && *end == '\0';
  if (!t_ok || !a_ok || !std::isfinite(f->at_s) || !std::isfinite(f->arg) || f->at_s < 0.0 ||
      f->arg <= 0.0) {
    *error = "bad time or argument in --fault " + spec;
    return false;
  }
  const bool whole = std::fabs(f->arg - std::round(f->arg)) < 1e-9;
  if (needs_failure_injection(f->kind) && (!whole || f->arg > 1e6)) {
    *error = "--fault " + spec + ": cycles must be a whole number up to 1e6";
    return false;
  }
  if (f->kind == FaultKind::kImuClip && (f->arg < 1.0 || f->arg > 32.0)) {
    *error = "--fault " + spec + ": accelerometer range must be 1..32 g (it has to hold gravity)";
    return false;
  }
  if (f->kind == FaultKind::kMagDisturb && f->arg > 180.0) {
    *error = "--fault " + spec + ": heading error must be up to 180 deg";
    return false;
  }
  if (f->kind == FaultKind::kMotorEfficiency && f->arg > 1.0) {
    *error = "--fault " + spec + ": efficiency must be in (0, 1]";
    return false;
  }
  f->expected = expected_action(*f);
  return true;
}

SafeAction expected_action(const Fault& f) {
  const commander::CommanderConfig com;  // dead-reckoning limits are not parameters
  const double mpc_period_s = 1.0 / param::get(param::Id::MPC_RATE_HZ);
  switch (f.kind) {
    case FaultKind::kGnssOutage:
      if (f.arg < com.mission_dead_reckoning_s) return SafeAction::kContinue;
      return f.arg < com.dead_reckoning_land_timeout_s ? SafeAction::kHold : SafeAction::kLand;
    case FaultKind::kMpcFail:
      return duration_s(f) >= param::get(param::Id::COM_MPC_LAND_T) ? SafeAction::kLand
                                                                    : SafeAction::kHold;
    case FaultKind::kMpcOverrun: {
      // The 400 Hz loop and the commander keep the last command while it is fresh.
      const double oldest_s = (f.arg + 1.0) * mpc_period_s;
      if (oldest_s < param::get(param::Id::COM_MPC_TOUT)) return SafeAction::kContinue;
      return oldest_s >= param::get(param::Id::COM_MPC_LAND_T) ? SafeAction::kLand
                                                               : SafeAction::kHold;
    }
    case FaultKind::kLinkLoss: {
      if (f.arg <= param::get(param::Id::COM_LINK_TOUT)) return SafeAction::kContinue;
      switch (static_cast<commander::LinkLossAction>(param::get_int(param::Id::COM_LINK_ACT))) {
        case commander::LinkLossAction::kContinue: return SafeAction::kContinue;
        case commander::LinkLossAction::kHold: return SafeAction::kHold;
        case commander::LinkLossAction::kLand: return SafeAction::kLand;
      }
      return SafeAction::kHold;
    }
    case FaultKind::kGnssDegrade:
      // Still fused (weighted by the reported accuracy): valid while the accuracy is below
      // the EKF's position validity threshold, else the estimator goes invalid (land).
      return kRtkFloatStdM < ekf::EkfConfig{}.position_valid_std_m ? SafeAction::kContinue
                                                                   : SafeAction::kLand;
    default: return SafeAction::kContinue;
  }
}

FaultInjector::FaultInjector(std::vector<Fault> faults) : faults_(std::move(faults)) {
  std::stable_sort(faults_.begin(), faults_.end(),
                   [](const Fault& a, const Fault& b) { return a.at_s < b.at_s; });
}

void FaultInjector::apply_start(Fault& f, const FaultObservation& obs, sitl::SitlVehicle* vehicle,
                                FlightOperator* op) {
  sitl::SensorFaults& sf = vehicle->faults();
  switch (f.kind) {
    case FaultKind::kGnssOutage: break;  // held every step below
    case FaultKind::kGnssSpike:
      sf.gnss_position_offset_m = Eigen::Vector3d(f.arg, 0.0, 0.0);
      sf.gnss_spike_pending = true;
      break;
    case FaultKind::kGyroBias:
      sf.gyro_offset_radps += Eigen::Vector3d::Constant(f.arg * kDegToRad);
      break;
    case FaultKind::kAccelBias: sf.accel_offset_mps2 += Eigen::Vector3d::Constant(f.arg); break;
    case FaultKind::kGyroSpike:
      sf.gyro_spike_radps = Eigen::Vector3d::Constant(f.arg);
      sf.gyro_spike_pending = true;
      break;
    case FaultKind::kMotorEfficiency: vehicle->set_motor_efficiency({f.arg, 1.0, 1.0, 1.0}); break;
    case FaultKind::kGust: {
      // Crosswind: horizontal, to the right of the ground track (north-east if at rest).
      const Eigen::Vector3d v(obs.true_velocity_mps.x(), obs.true_velocity_mps.y(), 0.0);
      gust_axis_ = v.norm() > 1.0 ? Eigen::Vector3d(-v.y(), v.x(), 0.0).normalized()
                                  : Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
      gust_start_s_ = f.at_s;
      gust_peak_mps_ = f.arg;
      break;
    }
    case FaultKind::kMpcFail:
    case FaultKind::kMpcOverrun:
      op->inject_failure(msg::VehicleCommand::FAILURE_UNIT_MPC,
                         f.kind == FaultKind::kMpcFail ? msg::VehicleCommand::FAILURE_TYPE_FAIL
                                                       : msg::VehicleCommand::FAILURE_TYPE_SLOW,
                         f.arg);
      break;
    case FaultKind::kLinkLoss: op->set_link_up(false); break;
    case FaultKind::kPitotStuck:
    case FaultKind::kPitotBlocked:
    case FaultKind::kPitotNan:
    case FaultKind::kGnssDrift:
    case FaultKind::kGnssDegrade:
    case FaultKind::kBaroStep:
    case FaultKind::kMagDisturb:
    case FaultKind::kImuClip: break;  // held every step below
  }
  if (obs.have_estimator) {
    f.count_at_start = f.kind == FaultKind::kBaroStep     ? obs.estimator.baro_rejected
                       : f.kind == FaultKind::kMagDisturb ? obs.estimator.mag_rejected
                                                          : obs.estimator.accel_clipped;
  }
}

void FaultInjector::hold_sensor_faults(const FaultObservation& obs,
                                       sitl::SitlVehicle* vehicle) const {
  sitl::SensorFaults& sf = vehicle->faults();
  sf.gnss_drift_m.setZero();
  sf.gnss_degraded_std_m = 0.0;
  sf.baro_offset_m = 0.0;
  sf.mag_heading_offset_rad = 0.0;
  sf.accel_vibration_mps2 = sf.accel_range_mps2 = 0.0;
  for (const Fault& f : faults_) {
    if (!f.started) continue;
    const double since_s = obs.mission_s - f.at_s;
    const bool active = since_s < duration_s(f);
    switch (f.kind) {
      case FaultKind::kGnssDrift:
        sf.gnss_drift_m.x() += f.arg * std::min(since_s / kDriftRampS, 1.0);
        break;
      case FaultKind::kGnssDegrade:
        if (active) sf.gnss_degraded_std_m = kRtkFloatStdM;
        break;
      case FaultKind::kBaroStep: sf.baro_offset_m += f.arg; break;  // stays
      case FaultKind::kMagDisturb:
        if (active) sf.mag_heading_offset_rad += f.arg * kDegToRad;
        break;
      case FaultKind::kImuClip:
        if (active) sf.accel_range_mps2 = sf.accel_vibration_mps2 = f.arg * kGravity_mps2;
        break;
      default: break;
    }
  }
}

void FaultInjector::track_sensor_fault(Fault& f, const FaultObservation& obs) {
  const double end_s = f.at_s + duration_s(f);
  if (obs.mission_s > end_s + kWatchAfterS || !obs.have_estimate) return;
  const auto& est = obs.estimate;
  f.valid_throughout &= est.position_valid && est.velocity_valid && est.attitude_valid;
  f.max_height_error_m =
      std::max(f.max_height_error_m, std::abs(est.position_m[2] - obs.true_position_m.z()));
  // World-frame attitude error (the EKF's convention): its vertical part is the heading error.
  const Eigen::Quaterniond q_est(est.q[0], est.q[1], est.q[2], est.q[3]);
  const double heading_deg =
      std::abs(ekf::quat_log(obs.true_attitude * q_est.normalized().conjugate()).z()) / kDegToRad;
  f.max_heading_error_deg = std::max(f.max_heading_error_deg, heading_deg);
  f.heading_error_at_watch_end_deg = heading_deg;  // the last value is at the watch end
  if (!obs.have_estimator) return;
  const msg::EstimatorStatus& es = obs.estimator;
  f.bias_adapted |= es.bias_adapting;
  if (f.kind == FaultKind::kImuClip) {
    f.clipping_flagged |= es.accel_clipping;
    f.clipped_samples = es.accel_clipped - f.count_at_start;
  } else {
    f.rejected =
        (f.kind == FaultKind::kBaroStep ? es.baro_rejected : es.mag_rejected) - f.count_at_start;
  }
}

void FaultInjector::track_estimator(Fault& f, const FaultObservation& obs, double err) {
  const auto& est = obs.estimate;
  const double end_s = f.at_s + duration_s(f);
  if (obs.mission_s > end_s + kWatchAfterS) return;
  const bool valid = est.position_valid && est.velocity_valid && est.attitude_valid;
  if (f.kind == FaultKind::kGnssOutage && obs.mission_s < end_s) {
    f.dead_reckoning_flagged |= est.dead_reckoning;
    f.valid_throughout &= valid;
    f.error_at_end_m = err;
  } else if (f.kind == FaultKind::kGnssOutage) {
    f.valid_throughout &= valid;
    const bool ok_now = !est.dead_reckoning && err <= kRecoveredErrorM;
    if (ok_now && f.recovered_after_s < 0.0) f.recovered_after_s = obs.mission_s - end_s;
    if (!ok_now) f.recovered_after_s = -1.0;  // must stay recovered
  } else {
    f.valid_throughout &= est.position_valid;
  }
  f.max_error_m = std::max(f.max_error_m, err);
}

void FaultInjector::step(const FaultObservation& obs, sitl::SitlVehicle* vehicle,
                         FlightOperator* op) {
  const double err = obs.have_estimate
                         ? (msg::to_eigen(obs.estimate.position_m) - obs.true_position_m).norm()
                         : 0.0;
  // A new failsafe transition is charged to the most recently injected fault.
  const bool new_transition = obs.status.transition_count != last_transition_count_;
  last_transition_count_ = obs.status.transition_count;
  Fault* latest = nullptr;
  bool outage = false, link_down = false;
  sitl::sensors::AirspeedFault pitot = sitl::sensors::AirspeedFault::kNone;
  for (Fault& f : faults_) {
    if (!f.started) {
      if (obs.mission_s < f.at_s) {
        f.baseline_error_m = err;
        continue;
      }
      f.started = true;
      apply_start(f, obs, vehicle, op);
    }
    latest = &f;
    const double end_s = f.at_s + duration_s(f);
    const bool active = obs.mission_s < end_s;
    if (!active) f.ended = true;
    if (f.kind == FaultKind::kGnssOutage && active) outage = true;
    if (f.kind == FaultKind::kLinkLoss && active) link_down = true;
    if (is_pitot(f.kind) && active) pitot = pitot_fault(f.kind);
    if (is_gnss(f.kind) && obs.have_estimate) track_estimator(f, obs, err);
    if (is_sensor(f.kind)) track_sensor_fault(f, obs);
    if (is_imu_bias(f.kind) && obs.have_estimator && obs.mission_s <= end_s + kWatchAfterS)
      f.bias_adapted |= obs.estimator.bias_adapting;
    if (f.kind == FaultKind::kMpcFail && obs.mission_s <= end_s + 1.0)
      f.mpc_failed_cycles += obs.new_mpc_failed_statuses;
    if (f.kind == FaultKind::kMpcOverrun && obs.mission_s <= end_s + 1.0)
      f.longest_command_gap_s = std::max(f.longest_command_gap_s, obs.mpc_command_age_s);
  }
  hold_sensor_faults(obs, vehicle);
  vehicle->faults().gnss_outage = outage;
  vehicle->faults().pitot = pitot;
  op->set_link_up(!link_down);
  vehicle->faults().wind_offset_ned_mps =
      gust_start_s_ >= 0.0
          ? wind::discrete_gust_ned_mps(
                {gust_start_s_, kGustDurationS, gust_axis_ * gust_peak_mps_}, obs.mission_s)
          : Eigen::Vector3d::Zero();
  if (latest != nullptr && new_transition && failsafe_reason(obs.status.last_reason)) {
    const SafeAction a = obs.status.nav_state == msg::CommanderStatus::NAV_LAND ? SafeAction::kLand
                         : obs.status.nav_state == msg::CommanderStatus::NAV_HOLD
                             ? SafeAction::kHold
                             : SafeAction::kContinue;
    if (static_cast<int>(a) > static_cast<int>(latest->observed)) {
      latest->observed = a;
      latest->failsafe_reason =
          commander::to_string(static_cast<commander::TransitionReason>(obs.status.last_reason));
      latest->failsafe_after_s = obs.mission_s - latest->at_s;
    }
  }
}

bool FaultInjector::as_expected(const Fault& f, bool flight_safe) const {
  if (!f.started || !flight_safe || f.observed != f.expected) return false;
  const double mpc_period_s = 1.0 / param::get(param::Id::MPC_RATE_HZ);
  switch (f.kind) {
    case FaultKind::kGnssOutage:
      // the estimator's targets hold for outages the mission rides through
      return f.expected != SafeAction::kContinue ||
             (f.ended && f.valid_throughout && f.dead_reckoning_flagged &&
              f.error_at_end_m <= 2.0 && f.recovered_after_s >= 0.0 && f.recovered_after_s <= 2.0);
    case FaultKind::kGnssSpike:
      return f.valid_throughout && f.max_error_m - f.baseline_error_m <= 0.1;
    // A slow drift cannot be told from motion without another absolute position reference:
    // the estimate follows it (the fault acted if the error grew by half the offset).
    case FaultKind::kGnssDrift: return f.valid_throughout && f.max_error_m >= 0.5 * f.arg;
    case FaultKind::kGnssDegrade: return f.valid_throughout;
    case FaultKind::kBaroStep: return f.valid_throughout && f.rejected > 0;
    case FaultKind::kMagDisturb:
      return f.valid_throughout && f.rejected > 0 && f.heading_error_at_watch_end_deg >= 0.0 &&
             f.heading_error_at_watch_end_deg <= kHeadingRecoveredDeg;
    case FaultKind::kImuClip: return f.clipping_flagged && f.clipped_samples > 0;
    case FaultKind::kMpcFail: return f.mpc_failed_cycles >= static_cast<long>(f.arg);
    case FaultKind::kMpcOverrun:
      return f.longest_command_gap_s >= f.arg * mpc_period_s;  // the outputs were missing
    default: return true;
  }
}

nlohmann::json FaultInjector::to_json(bool flight_safe) const {
  nlohmann::json a = nlohmann::json::array();
  for (const Fault& f : faults_) {
    nlohmann::json j = {{"kind", to_string(f.kind)},
                        {"at_s", f.at_s},
                        {"arg", f.arg},
                        {"injected", f.started},
                        {"expected", to_string(f.expected)},
                        {"observed", to_string(f.observed)}};
    if (!f.failsafe_reason.empty()) {
      j["failsafe_reason"] = f.failsafe_reason;
      j["failsafe_after_s"] = f.failsafe_after_s;
    }
    if (is_gnss(f.kind)) {
      j["valid_throughout"] = f.valid_throughout;
      j["max_error_m"] = f.max_error_m;
      j["baseline_error_m"] = f.baseline_error_m;
    }
    if (f.kind == FaultKind::kGnssOutage) {
      j["dead_reckoning_flagged"] = f.dead_reckoning_flagged;
      j["error_at_end_m"] = f.error_at_end_m;
      j["recovered_after_s"] = f.recovered_after_s;
    }
    if (is_sensor(f.kind)) {
      j["valid_throughout"] = f.valid_throughout;
      j["max_height_error_m"] = f.max_height_error_m;
      j["max_heading_error_deg"] = f.max_heading_error_deg;
      j["heading_error_at_watch_end_deg"] = f.heading_error_at_watch_end_deg;
      j["bias_adapted"] = f.bias_adapted;
      if (f.kind == FaultKind::kImuClip) {
        j["clipping_flagged"] = f.clipping_flagged;
        j["clipped_samples"] = f.clipped_samples;
      } else {
        j["rejected_samples"] = f.rejected;
      }
    }
    if (is_imu_bias(f.kind)) j["bias_adapted"] = f.bias_adapted;
    if (f.kind == FaultKind::kMpcFail) j["mpc_failed_cycles"] = f.mpc_failed_cycles;
    if (f.kind == FaultKind::kMpcOverrun) j["longest_command_gap_s"] = f.longest_command_gap_s;
    j["as_expected"] = as_expected(f, flight_safe);
    a.push_back(j);
  }
  return a;
}

bool FaultInjector::all_as_expected(bool flight_safe) const {
  return std::all_of(faults_.begin(), faults_.end(),
                     [&](const Fault& f) { return as_expected(f, flight_safe); });
}

}  // namespace apflight::sitl_app
