#pragma once
// Sensor fault injection for SITL runs (--fault KIND@T[:ARG], T in seconds after mission
// start) and the estimator's response to each fault:
//   gnss_outage@T:D   no GNSS fix for D seconds (expected: estimate stays valid, flagged as
//                     dead reckoning; error at the end <= 2 m; recovery within 2 s of the return)
//   gnss_spike@T:M    one GNSS sample displaced M metres north (expected: rejected by the gate,
//                     estimate moved <= 0.1 m)
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apflight/msg/vehicle_state.hpp"
#include "vehicle/sitl_vehicle.hpp"

namespace apflight::sitl_app {

struct SensorFault {
  enum class Kind { kGnssOutage, kGnssSpike } kind = Kind::kGnssOutage;
  double at_s = 0.0;  // mission time
  double arg = 0.0;   // outage duration [s] or spike size [m]
  // measured response
  bool started = false;
  bool ended = false;
  bool dead_reckoning_flagged = false;
  bool valid_throughout = true;
  double max_error_m = 0.0;         // estimate position error from the fault to 2 s after its end
  double error_at_end_m = 0.0;      // outage: at the GNSS return
  double recovered_after_s = -1.0;  // outage: dead-reckoning cleared and error <= 0.15 m again
  double baseline_error_m = 0.0;    // error just before the fault
};

// Parses "gnss_outage@6:5"; false with *error on bad input.
bool parse_fault(const std::string& spec, SensorFault* f, std::string* error);

class FaultInjector {
 public:
  explicit FaultInjector(std::vector<SensorFault> faults) : faults_(std::move(faults)) {}
  // Once per physics step during the mission: applies the faults to the vehicle's sensors and
  // records the estimator's response (estimate vs ground truth).
  void step(double mission_s, sitl::SitlVehicle* vehicle, const msg::VehicleState& est,
            const Eigen::Vector3d& true_position_m);
  nlohmann::json to_json() const;
  // True if every fault met its expected response.
  bool all_as_expected() const;

 private:
  std::vector<SensorFault> faults_;
};

}  // namespace apflight::sitl_app
