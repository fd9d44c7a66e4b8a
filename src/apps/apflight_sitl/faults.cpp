#include "apflight_sitl/sensor_faults.hpp"

#include <cmath>

namespace apflight::sitl_app {

namespace {
constexpr double kRecoveredErrorM = 0.15;
constexpr double kWatchAfterS = 2.0;
}  // namespace

bool parse_fault(const std::string& spec, SensorFault* f, std::string* error) {
  const auto at = spec.find('@');
  const auto colon = spec.find(':', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || colon == std::string::npos) {
    *error = "--fault expects KIND@T:ARG, e.g. gnss_outage@6:5 or gnss_spike@8:50";
    return false;
  }
  const std::string kind = spec.substr(0, at);
  if (kind == "gnss_outage") {
    f->kind = SensorFault::Kind::kGnssOutage;
  } else if (kind == "gnss_spike") {
    f->kind = SensorFault::Kind::kGnssSpike;
  } else {
    *error = "unknown fault '" + kind + "' (gnss_outage, gnss_spike)";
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
  return true;
}

void FaultInjector::step(double mission_s, sitl::SitlVehicle* vehicle, const msg::VehicleState& est,
                         const Eigen::Vector3d& true_position_m) {
  const double err =
      (Eigen::Vector3d(est.position_m[0], est.position_m[1], est.position_m[2]) - true_position_m)
          .norm();
  bool outage = false;
  for (SensorFault& f : faults_) {
    const double end_s = f.kind == SensorFault::Kind::kGnssOutage ? f.at_s + f.arg : f.at_s;
    if (!f.started) {
      if (mission_s < f.at_s) {
        f.baseline_error_m = err;
        continue;
      }
      f.started = true;
      if (f.kind == SensorFault::Kind::kGnssSpike) {
        vehicle->faults().gnss_position_offset_m = Eigen::Vector3d(f.arg, 0.0, 0.0);
        vehicle->faults().gnss_spike_pending = true;
      }
    }
    if (mission_s > end_s + kWatchAfterS) continue;
    if (f.kind == SensorFault::Kind::kGnssOutage && mission_s < end_s) {
      outage = true;
      f.dead_reckoning_flagged |= est.dead_reckoning;
      f.valid_throughout &= est.position_valid && est.velocity_valid && est.attitude_valid;
      f.error_at_end_m = err;
    } else if (f.kind == SensorFault::Kind::kGnssOutage) {
      f.ended = true;
      f.valid_throughout &= est.position_valid && est.velocity_valid && est.attitude_valid;
      const bool ok_now = !est.dead_reckoning && err <= kRecoveredErrorM;
      if (ok_now && f.recovered_after_s < 0.0) f.recovered_after_s = mission_s - end_s;
      if (!ok_now) f.recovered_after_s = -1.0;  // must stay recovered
    } else {
      f.ended = true;
      f.valid_throughout &= est.position_valid;
    }
    f.max_error_m = std::max(f.max_error_m, err);
  }
  vehicle->faults().gnss_outage = outage;
}

nlohmann::json FaultInjector::to_json() const {
  nlohmann::json a = nlohmann::json::array();
  for (const SensorFault& f : faults_) {
    nlohmann::json j = {
        {"kind", f.kind == SensorFault::Kind::kGnssOutage ? "gnss_outage" : "gnss_spike"},
        {"at_s", f.at_s},
        {"arg", f.arg},
        {"injected", f.started},
        {"valid_throughout", f.valid_throughout},
        {"max_error_m", f.max_error_m},
        {"baseline_error_m", f.baseline_error_m}};
    if (f.kind == SensorFault::Kind::kGnssOutage) {
      j["dead_reckoning_flagged"] = f.dead_reckoning_flagged;
      j["error_at_end_m"] = f.error_at_end_m;
      j["recovered_after_s"] = f.recovered_after_s;
    }
    j["as_expected"] =
        f.started && f.ended &&
        (f.kind == SensorFault::Kind::kGnssOutage
             ? f.valid_throughout && f.dead_reckoning_flagged && f.error_at_end_m <= 2.0 &&
                   f.recovered_after_s >= 0.0 && f.recovered_after_s <= 2.0
             : f.valid_throughout && f.max_error_m - f.baseline_error_m <= 0.1);
    a.push_back(j);
  }
  return a;
}

bool FaultInjector::all_as_expected() const {
  for (const auto& j : to_json()) {
    if (!j["as_expected"].get<bool>()) return false;
  }
  return true;
}

}  // namespace apflight::sitl_app
