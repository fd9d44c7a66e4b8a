// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The simulated vehicle as the firmware sees it: a CVODE plant, its sensors and the wind,
// connected to the firmware only through bus topics. Inputs: dshot_frames (decoded, CRC
// checked). Outputs: sensor_imu, sensor_gnss, sensor_baro, sensor_mag, sensor_airspeed,
// battery_status (the power module's reading of the simulated pack), sim_ground_truth.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "aero/aero_model.hpp"
#include "apflight/msg/topics.hpp"
#include "battery/battery.hpp"
#include "bus/topic.hpp"
#include "plant/plant.hpp"
#include "sensors/airspeed.hpp"
#include "sensors/barometer.hpp"
#include "sensors/gnss.hpp"
#include "sensors/imu.hpp"
#include "sensors/magnetometer.hpp"
#include "wind/wind_model.hpp"

namespace apflight::sitl {

struct SitlVehicleConfig {
  std::string airframe = "lyu_global";
  std::string airframe_dir;  // empty: aero::default_airframe_dir()
  // Not empty: fly this airframe file instead of the named one (any bundled format); its
  // vehicle section, if it has one, replaces the plant's mass, inertia and motors.
  std::string airframe_file;
  PlantParams plant;  // SIM_* parameters are applied by from_params()
  sensors::SensorNoise noise;
  uint64_t seed = 1;
  double physics_rate_hz = 2000.0;
  double dshot_timeout_s = 0.05;
  wind::WindConfig wind;
  Eigen::Vector3d start_position_ned_m = Eigen::Vector3d::Zero();
  double start_heading_rad = 0.0;
  // Motor thrusts at the start (0: on the ground, motors off). Tests that start airborne set the
  // hover split m g / 4 so the vehicle does not drop while the firmware spins up.
  double start_motor_thrust_n = 0.0;
  bool pitot = false;  // a pitot-static airspeed sensor along x_b (SIM_PITOT_EN)
  sensors::AirspeedParams pitot_params;
  battery::PackParams battery;
  battery::RotorPowerParams rotor_power;

  // Plant mass, inertia, geometry, motors and physics rate from the SIM_* parameters.
  static SitlVehicleConfig from_params();
};

// Faults the simulator can inject (sensor and actuator side).
struct SensorFaults {
  bool gnss_outage = false;
  Eigen::Vector3d gnss_position_offset_m =
      Eigen::Vector3d::Zero();  // added to one sample when armed
  bool gnss_spike_pending = false;
  Eigen::Vector3d gyro_offset_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_offset_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_spike_radps = Eigen::Vector3d::Zero();  // added to one sample when armed
  bool gyro_spike_pending = false;
  Eigen::Vector3d wind_offset_ned_mps = Eigen::Vector3d::Zero();  // added to the modelled wind
  sensors::AirspeedFault pitot = sensors::AirspeedFault::kNone;
  Eigen::Vector3d gnss_drift_m = Eigen::Vector3d::Zero();  // added to every GNSS position
  double gnss_degraded_std_m = 0.0;     // > 0: RTK float, position noise and accuracy this large
  double baro_offset_m = 0.0;           // added to the barometric altitude
  double mag_heading_offset_rad = 0.0;  // field rotated about the world vertical (nearby iron)
  // Vibration on the accelerometer (peak per axis) and its range while > 0 (clipping).
  double accel_vibration_mps2 = 0.0;
  double accel_range_mps2 = 0.0;
};

struct SitlVehicleStats {
  uint64_t steps = 0;
  uint64_t dshot_frames = 0;
  uint64_t dshot_bad_crc = 0;
  uint64_t dshot_timeouts = 0;  // motor spin-downs for lack of valid frames
};

class SitlVehicle {
 public:
  bool init(const SitlVehicleConfig& cfg, std::string* error);

  // Publishes every sensor sample due at t_us (and ground truth) for the state at t_us.
  void publish_sensors(uint64_t t_us);
  // Reads the newest dshot_frames and holds the decoded throttles for the next step.
  void apply_actuators(uint64_t t_us);
  // Integrates one physics step. False if the plant failed (state left finite).
  bool step();

  uint64_t step_us() const { return step_us_; }
  const Plant& plant() const { return *plant_; }
  const PlantOutputs& outputs() { return plant_->outputs(); }
  const Eigen::Vector3d& wind_ned_mps() const { return wind_ned_; }
  SensorFaults& faults() { return faults_; }
  void set_motor_efficiency(const std::array<double, kNumMotors>& e) {
    plant_->set_motor_efficiency(e);
  }
  const SitlVehicleStats& stats() const { return stats_; }

 private:
  sensors::VehicleTruth truth(uint64_t t_us);
  // The airframe model (named or from cfg_.airframe_file, whose vehicle goes into cfg_.plant).
  bool load_airframe(std::string* error);
  // Draws the motors' and avionics' power from the pack up to t_us; publishes at 10 Hz.
  void update_battery(uint64_t t_us);
  // The IMU's specific force with the injected bias step, vibration and clipping.
  Eigen::Vector3d faulty_accel_mps2(const Eigen::Vector3d& accel_b_mps2, uint64_t t_us,
                                    bool* clipped) const;
  // The magnetometer's field with the injected heading disturbance.
  Eigen::Vector3d disturbed_field_gauss(const Eigen::Vector3d& field_b_gauss,
                                        const Eigen::Quaterniond& b_to_ned) const;

  SitlVehicleConfig cfg_;
  std::unique_ptr<aero::AeroModel> aero_;
  std::unique_ptr<Plant> plant_;
  std::unique_ptr<sensors::Imu> imu_;
  std::unique_ptr<sensors::Gnss> gnss_;
  std::unique_ptr<sensors::Barometer> baro_;
  std::unique_ptr<sensors::Magnetometer> mag_;
  std::unique_ptr<sensors::AirspeedSensor> pitot_;  // null without a pitot
  std::unique_ptr<wind::WindModel> wind_;
  Eigen::Vector3d wind_ned_ = Eigen::Vector3d::Zero();
  uint64_t step_us_ = 500;
  double dt_s_ = 0.0005;
  std::array<double, kNumMotors> throttle_{};
  std::array<uint64_t, kNumMotors> last_valid_frame_us_{};
  SensorFaults faults_;
  SitlVehicleStats stats_;
  std::unique_ptr<battery::Pack> battery_;
  uint64_t battery_drawn_us_ = 0;  // the pack has supplied the motors up to this time
  uint64_t next_battery_us_ = 0;
  bus::Subscription<msg::DshotFrames> dshot_sub_{0};
  bus::Publication<msg::SensorImu> imu_pub_{0};
  bus::Publication<msg::SensorGnss> gnss_pub_{0};
  bus::Publication<msg::SensorBaro> baro_pub_{0};
  bus::Publication<msg::SensorMag> mag_pub_{0};
  bus::Publication<msg::SensorAirspeed> airspeed_pub_{0};
  bus::Publication<msg::BatteryStatus> battery_pub_{0};
  bus::Publication<msg::SimGroundTruth> truth_pub_{0};
};

}  // namespace apflight::sitl
