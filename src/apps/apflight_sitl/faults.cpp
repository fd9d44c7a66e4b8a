#include "apflight_sitl/faults.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "apflight/msg/vehicle_command.hpp"
#include "apflight_sitl/flight_operator.hpp"
#include "commander/commander.hpp"
#include "param/param.hpp"
#include "wind/wind_model.hpp"

namespace apflight::sitl_app {

namespace {

constexpr double kRecoveredErrorM = 0.15;
constexpr double kWatchAfterS = 2.0;
constexpr double kGustDurationS = 2.0;
constexpr double kDegToRad = M_PI / 180.0;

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
  return k == FaultKind::kGnssOutage || k == FaultKind::kGnssSpike;
}

// Seconds the fault lasts (0: an event at at_s).
double duration_s(const Fault& f) {
  const double mpc_period_s = 1.0 / param::get(param::Id::MPC_RATE_HZ);
  switch (f.kind) {
    case FaultKind::kGnssOutage:
    case FaultKind::kLinkLoss:
    case FaultKind::kPitotStuck:
    case FaultKind::kPitotBlocked:
    case FaultKind::kPitotNan: return f.arg;
    case FaultKind::kGust: return kGustDurationS;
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
    case FaultKind::kPitotNan: break;  // held every step below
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
                         ? (Eigen::Vector3d(obs.estimate.position_m[0], obs.estimate.position_m[1],
                                            obs.estimate.position_m[2]) -
                            obs.true_position_m)
                               .norm()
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
    if (f.kind == FaultKind::kMpcFail && obs.mission_s <= end_s + 1.0)
      f.mpc_failed_cycles += obs.new_mpc_failed_statuses;
    if (f.kind == FaultKind::kMpcOverrun && obs.mission_s <= end_s + 1.0)
      f.longest_command_gap_s = std::max(f.longest_command_gap_s, obs.mpc_command_age_s);
  }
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
