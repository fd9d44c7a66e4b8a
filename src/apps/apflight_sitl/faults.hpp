// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Fault injection for SITL runs (--fault KIND@T:ARG, repeatable, T in seconds after the mission
// starts), the safe behaviour each fault must produce and the check that it did.
//
//   kind            ARG                     acts on                       expected
//   gnss_outage     duration [s]            GNSS receiver                 continue below the
//                                           commander's 8 s mission dead-reckoning limit, hold
//                                           below its 10 s limit, else land
//   gnss_spike      north offset [m]        one GNSS sample               continue (rejected)
//   gyro_bias       step [deg/s], 3 axes    IMU from T on                 continue
//   accel_bias      step [m/s^2], 3 axes    IMU from T on                 continue
//   gyro_spike      [rad/s], 3 axes         one IMU sample                continue
//   motor_eff       efficiency 0..1         motor 0 from T on (plant)     continue
//   gust            peak [m/s]              2 s 1-cosine crosswind gust   continue
//   mpc_fail        cycles                  MPC solver reports failure    hold; land if it
//                                           lasts COM_MPC_LAND_T
//   mpc_overrun     cycles                  MPC publishes nothing         continue while the
//                                           last command stays fresher than COM_MPC_TOUT,
//                                           else hold
//   link_loss       duration [s]            offboard heartbeats stop      continue below
//                                           COM_LINK_TOUT, else COM_LINK_ACT (hold)
//   pitot_stuck     duration [s]            pitot holds its reading       continue (pitot
//   pitot_blocked   duration [s]            pitot reads ~0 (total port)   dropped by the
//   pitot_nan       duration [s]            pitot reads NaN               wind estimate)
//                   (the pitot faults need SIM_PITOT_EN = 1)
//   gnss_drift      offset [m]              GNSS position, north, ramping continue (slower
//                                           to ARG over 10 s, then held   than any gate:
//                                           (multipath)                   followed)
//   gnss_degrade    duration [s]            GNSS RTK float: 0.5 m noise   continue while 0.5 m
//                                           and accuracy                  is below the EKF's
//                                                                         position validity
//   baro_step       offset [m]              barometer from T on           continue (offset
//                                                                         re-referenced)
//   mag_disturb     heading error [deg]     magnetometer, 5 s             continue (rejected)
//   imu_clip        range [g]               accelerometer: range ARG g,   continue (flagged,
//                                           vibration of that peak, 5 s   clipped samples
//                                                                         de-weighted)
// Firmware-side faults (mpc_*) go through vehicle_command CMD_INJECT_FAILURE with
// SYS_FAILURE_EN set, like PX4's failure injection; the rest act in the simulator.
// The observed behaviour is the most severe commander failsafe (commander_status) between the
// fault's injection and the next fault's (or the end of the flight); GNSS and the other sensor
// faults also check the estimator's response (error, validity, rejection, recovery, flags).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apflight/msg/commander_status.hpp"
#include "apflight/msg/estimator_status.hpp"
#include "apflight/msg/vehicle_state.hpp"
#include "vehicle/sitl_vehicle.hpp"

namespace apflight::sitl_app {

class FlightOperator;

enum class FaultKind {
  kGnssOutage,
  kGnssSpike,
  kGyroBias,
  kAccelBias,
  kGyroSpike,
  kMotorEfficiency,
  kGust,
  kMpcFail,
  kMpcOverrun,
  kLinkLoss,
  kPitotStuck,
  kPitotBlocked,
  kPitotNan,
  kGnssDrift,
  kGnssDegrade,
  kBaroStep,
  kMagDisturb,
  kImuClip,
};
const char* to_string(FaultKind k);

// What the vehicle does about a fault, in increasing severity.
enum class SafeAction { kContinue = 0, kHold = 1, kLand = 2 };
const char* to_string(SafeAction a);

struct Fault {
  FaultKind kind = FaultKind::kGnssOutage;
  double at_s = 0.0;  // mission time
  double arg = 0.0;
  SafeAction expected = SafeAction::kContinue;  // set by FaultInjector from the parameters
  // observed
  bool started = false;
  bool ended = false;
  SafeAction observed = SafeAction::kContinue;
  std::string failsafe_reason;  // of the most severe failsafe seen
  double failsafe_after_s = -1.0;
  bool acted = false;  // evidence the fault reached its target (see faults.cpp)
  long mpc_failed_cycles = 0;
  double longest_command_gap_s = 0.0;
  // GNSS faults: the estimator's response
  bool dead_reckoning_flagged = false;
  bool valid_throughout = true;
  double max_error_m = 0.0;         // estimate position error from the fault to 2 s after its end
  double error_at_end_m = 0.0;      // outage: at the GNSS return
  double recovered_after_s = -1.0;  // outage: dead-reckoning cleared and error <= 0.15 m again
  double baseline_error_m = 0.0;    // error just before the fault
  // Sensor faults: the estimator's response (fault to 2 s after its end)
  double max_height_error_m = 0.0;  // |estimated - true| down position
  double max_heading_error_deg = 0.0;
  double heading_error_at_watch_end_deg = -1.0;  // 2 s after the end
  bool clipping_flagged = false;                 // estimator_status.accel_clipping seen
  std::uint32_t clipped_samples = 0;             // counted by the estimator during the fault
  std::uint32_t count_at_start = 0;  // estimator counter at the start: rejections, clips
  std::uint32_t rejected = 0;        // of the faulty sensor since the start
  bool bias_adapted = false;         // estimator_status.bias_adapting seen (IMU bias faults too)
};

// Parses "gnss_outage@6:5"; false with *error on bad input.
bool parse_fault(const std::string& spec, Fault* f, std::string* error);
// The expected safe action for this fault under the current parameters.
SafeAction expected_action(const Fault& f);
// True for faults injected inside the firmware (need SYS_FAILURE_EN).
bool needs_failure_injection(FaultKind k);

// What the injector observes of the vehicle in one physics step.
struct FaultObservation {
  double mission_s = 0.0;
  msg::VehicleState estimate{};
  bool have_estimate = false;
  msg::CommanderStatus status{};
  Eigen::Vector3d true_position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond true_attitude = Eigen::Quaterniond::Identity();  // body -> NED
  msg::EstimatorStatus estimator{};
  bool have_estimator = false;
  int new_mpc_failed_statuses = 0;  // STATUS_FAILED mpc_status messages this step
  double mpc_command_age_s = 0.0;   // now minus the newest mpc_command's timestamp
};

class FaultInjector {
 public:
  explicit FaultInjector(std::vector<Fault> faults);
  // Once per physics step from the mission start to the end of the flight: applies due faults
  // (simulator side on the vehicle, firmware side through the operator's commands) and
  // records the vehicle's response.
  void step(const FaultObservation& obs, sitl::SitlVehicle* vehicle, FlightOperator* op);
  nlohmann::json to_json(bool flight_safe) const;
  // Every fault injected, acted and was handled as expected, and the flight ended safely.
  bool all_as_expected(bool flight_safe) const;
  bool empty() const { return faults_.empty(); }

 private:
  bool as_expected(const Fault& f, bool flight_safe) const;
  void track_estimator(Fault& f, const FaultObservation& obs, double err);
  void track_sensor_fault(Fault& f, const FaultObservation& obs);
  void hold_sensor_faults(const FaultObservation& obs, sitl::SitlVehicle* vehicle) const;
  void apply_start(Fault& f, const FaultObservation& obs, sitl::SitlVehicle* vehicle,
                   FlightOperator* op);

  std::vector<Fault> faults_;  // sorted by injection time
  Eigen::Vector3d gust_axis_ = Eigen::Vector3d::UnitY();
  double gust_start_s_ = -1.0, gust_peak_mps_ = 0.0;
  uint32_t last_transition_count_ = 0;
};

}  // namespace apflight::sitl_app
