// SPDX-License-Identifier: BSD-3-Clause
#include "vehicle/sitl_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "aero/airframe_loader.hpp"
#include "dshot/dshot_frame.hpp"
#include "param/param.hpp"
#include "sensors/saturate.hpp"
#include "sensors/vibration.hpp"

namespace apflight::sitl {

SitlVehicleConfig SitlVehicleConfig::from_params() {
  SitlVehicleConfig c;
  c.physics_rate_hz = param::get(param::Id::SIM_PHYS_RATE);
  c.plant.mass_kg = param::get(param::Id::SIM_MASS);
  c.plant.inertia_kgm2 =
      Eigen::Vector3d(param::get(param::Id::SIM_IXX), param::get(param::Id::SIM_IYY),
                      param::get(param::Id::SIM_IZZ))
          .asDiagonal();
  c.plant.motor_time_constant_s = param::get(param::Id::SIM_MOT_TAU);
  c.plant.motor_curve.max_thrust_n = param::get(param::Id::SIM_MOT_MAX_N);
  c.plant.motor_curve.quadratic_k = param::get(param::Id::SIM_MOT_QUAD_K);
  c.plant.geometry.arm_y_m = param::get(param::Id::SIM_ARM_Y);
  c.plant.geometry.arm_z_m = param::get(param::Id::SIM_ARM_Z);
  c.plant.geometry.torque_coefficient_m = param::get(param::Id::SIM_CM);
  c.dshot_timeout_s = param::get(param::Id::SIM_DSHOT_TOUT);
  c.pitot = param::get_bool(param::Id::SIM_PITOT_EN);
  c.battery.cells = param::get_int(param::Id::SIM_BAT_CELLS);
  c.battery.capacity_mah = param::get(param::Id::SIM_BAT_CAP);
  c.battery.internal_resistance_ohm = param::get(param::Id::SIM_BAT_R);
  c.battery.avionics_w = param::get(param::Id::SIM_BAT_AVI_W);
  c.rotor_power.rotor_diameter_m = param::get(param::Id::SIM_PROP_D);
  c.rotor_power.efficiency = param::get(param::Id::SIM_PWR_EFF);
  return c;
}

bool SitlVehicle::load_airframe(std::string* error) {
  if (cfg_.airframe_file.empty()) {
    const std::filesystem::path dir = cfg_.airframe_dir.empty()
                                          ? aero::default_airframe_dir()
                                          : std::filesystem::path(cfg_.airframe_dir);
    aero_ = aero::load_airframe(cfg_.airframe, dir, error);
    return aero_ != nullptr;
  }
  auto file = aero::load_airframe_file(cfg_.airframe_file, error);
  if (!file) return false;
  if (file->vehicle) apply_vehicle_description(*file->vehicle, &cfg_.plant);
  aero_ = std::move(file->model);
  return true;
}

bool SitlVehicle::init(const SitlVehicleConfig& cfg, std::string* error) {
  cfg_ = cfg;
  if (!load_airframe(error)) return false;
  if (const char* e = plant_params_error(cfg_.plant)) {
    *error = std::string("plant parameters: ") + e;
    return false;
  }
  if (const char* e = battery::pack_params_error(cfg.battery)) {
    *error = std::string("battery: ") + e;
    return false;
  }
  battery_ = std::make_unique<battery::Pack>(cfg.battery);
  battery_drawn_us_ = next_battery_us_ = 0;
  const double steps = 1e6 / cfg.physics_rate_hz;
  if (!(cfg.physics_rate_hz > 0.0) || std::fabs(steps - std::round(steps)) > 1e-9) {
    *error = "physics rate must give a whole number of microseconds per step";
    return false;
  }
  step_us_ = static_cast<uint64_t>(std::llround(steps));
  dt_s_ = static_cast<double>(step_us_) * 1e-6;
  std::string werr;
  if (!wind::WindModel::validate(cfg.wind, &werr)) {
    *error = "wind: " + werr;
    return false;
  }
  wind_ = std::make_unique<wind::WindModel>(cfg.wind);
  plant_ = std::make_unique<Plant>(cfg_.plant, aero_.get());
  if (!plant_->ok()) {
    *error = std::string("plant: ") + plant_->error();
    return false;
  }
  PlantState s0;
  s0.position_ned_m = cfg.start_position_ned_m;
  s0.attitude_b_to_ned = upright_attitude(cfg.start_heading_rad);
  s0.motor_thrust_n.fill(cfg.start_motor_thrust_n);
  if (!plant_->reset(s0)) {
    *error = std::string("plant reset: ") + plant_->error();
    return false;
  }
  // Each sensor gets its own stream derived from the run seed.
  sensors::ImuParams ip;
  ip.noise = cfg.noise.imu;
  ip.seed = cfg.seed * 1000 + 1;
  sensors::GnssParams gp;
  gp.noise = cfg.noise.gnss;
  gp.seed = cfg.seed * 1000 + 2;
  sensors::BaroParams bp;
  bp.noise = cfg.noise.baro;
  bp.seed = cfg.seed * 1000 + 3;
  sensors::MagParams mp;
  mp.noise = cfg.noise.mag;
  mp.seed = cfg.seed * 1000 + 4;
  imu_ = std::make_unique<sensors::Imu>(ip);
  gnss_ = std::make_unique<sensors::Gnss>(gp);
  baro_ = std::make_unique<sensors::Barometer>(bp);
  mag_ = std::make_unique<sensors::Magnetometer>(mp);
  pitot_.reset();
  if (cfg.pitot) {
    if (const char* e = sensors::airspeed_params_error(cfg.pitot_params)) {
      *error = std::string("pitot: ") + e;
      return false;
    }
    sensors::AirspeedParams ap = cfg.pitot_params;
    ap.seed = cfg.seed * 1000 + 6;
    pitot_ = std::make_unique<sensors::AirspeedSensor>(ap);
  }
  throttle_.fill(cfg_.plant.motor_curve.throttle_from_thrust(cfg.start_motor_thrust_n));
  last_valid_frame_us_.fill(0);
  return true;
}

sensors::VehicleTruth SitlVehicle::truth(uint64_t t_us) {
  const PlantState& s = plant_->state();
  const PlantOutputs& o = plant_->outputs();
  sensors::VehicleTruth t;
  t.time_us = t_us;
  t.position_ned_m = s.position_ned_m;
  t.velocity_ned_mps = s.velocity_ned_mps;
  t.attitude_b_to_ned = s.attitude_b_to_ned;
  t.body_rate_radps = s.body_rate_radps;
  t.specific_force_b_mps2 = o.specific_force_b_mps2;
  return t;
}

Eigen::Vector3d SitlVehicle::faulty_accel_mps2(const Eigen::Vector3d& accel_b_mps2, uint64_t t_us,
                                               bool* clipped) const {
  const Eigen::Vector3d a = accel_b_mps2 + faults_.accel_offset_mps2;
  *clipped = false;
  if (!(faults_.accel_vibration_mps2 > 0.0)) return a;
  const double t_s = static_cast<double>(t_us) * 1e-6;
  return sensors::saturate(a + sensors::vibration_mps2(t_s, faults_.accel_vibration_mps2),
                           faults_.accel_range_mps2, clipped);
}

Eigen::Vector3d SitlVehicle::disturbed_field_gauss(const Eigen::Vector3d& field_b_gauss,
                                                   const Eigen::Quaterniond& b_to_ned) const {
  if (faults_.mag_heading_offset_rad == 0.0) return field_b_gauss;
  // A nearby field that turns the measured one about the world vertical: a heading error of
  // exactly the offset, whatever the attitude.
  const Eigen::Quaterniond turn(
      Eigen::AngleAxisd(faults_.mag_heading_offset_rad, Eigen::Vector3d::UnitZ()));
  return b_to_ned.conjugate() * (turn * (b_to_ned * field_b_gauss));
}

void SitlVehicle::publish_sensors(uint64_t t_us) {
  const sensors::VehicleTruth tr = truth(t_us);
  const PlantOutputs& o = plant_->outputs();
  {
    msg::SimGroundTruth g{};
    g.timestamp = t_us;
    for (int i = 0; i < 3; ++i) {
      g.position_m[i] = tr.position_ned_m[i];
      g.velocity_mps[i] = tr.velocity_ned_mps[i];
      g.angular_velocity_radps[i] = tr.body_rate_radps[i];
      g.specific_force_mps2[i] = tr.specific_force_b_mps2[i];
      g.wind_mps[i] = wind_ned_[i];
    }
    g.q[0] = tr.attitude_b_to_ned.w();
    g.q[1] = tr.attitude_b_to_ned.x();
    g.q[2] = tr.attitude_b_to_ned.y();
    g.q[3] = tr.attitude_b_to_ned.z();
    for (int i = 0; i < kNumMotors; ++i)
      g.motor_thrust_n[i] = static_cast<float>(o.motor_thrust_n[i]);
    g.airspeed_mps = static_cast<float>(o.air.airspeed_mps);
    g.alpha_rad = static_cast<float>(o.air.alpha_rad);
    g.beta_rad = static_cast<float>(o.air.beta_rad);
    g.ground_contact = o.ground_contact;
    truth_pub_.publish(g);
  }
  if (auto s = imu_->update(tr)) {
    msg::SensorImu m{};
    m.timestamp = t_us;
    m.timestamp_sample = s->timestamp_us;
    m.device_id = 1;
    m.dt_us = static_cast<uint32_t>(std::llround(1e6 / imu_->params().rate_hz));
    Eigen::Vector3d gyro = s->gyro_b_radps + faults_.gyro_offset_radps;
    if (faults_.gyro_spike_pending) {
      gyro += faults_.gyro_spike_radps;
      faults_.gyro_spike_pending = false;
    }
    bool vibration_clipped = false;
    const Eigen::Vector3d accel = faulty_accel_mps2(s->accel_b_mps2, t_us, &vibration_clipped);
    for (int i = 0; i < 3; ++i) {
      m.gyro_radps[i] = static_cast<float>(gyro[i]);
      m.accel_mps2[i] = static_cast<float>(accel[i]);
    }
    m.clip_mask = static_cast<uint8_t>((s->accel_clipped || vibration_clipped ? 0x07 : 0) |
                                       (s->gyro_clipped ? 0x38 : 0));
    imu_pub_.publish(m);
  }
  gnss_->set_outage(faults_.gnss_outage);
  gnss_->set_degraded_position_std(faults_.gnss_degraded_std_m);
  if (auto s = gnss_->update(tr)) {
    msg::SensorGnss m{};
    m.timestamp = t_us;
    m.timestamp_sample = s->time_of_validity_us;
    Eigen::Vector3d p = s->position_ned_m;
    if (s->fix_type != sensors::GnssFixType::kNoFix) p += faults_.gnss_drift_m;
    if (faults_.gnss_spike_pending && s->fix_type != sensors::GnssFixType::kNoFix) {
      p += faults_.gnss_position_offset_m;
      faults_.gnss_spike_pending = false;
    }
    for (int i = 0; i < 3; ++i) {
      m.position_m[i] = p[i];
      m.velocity_mps[i] = static_cast<float>(s->velocity_ned_mps[i]);
    }
    m.position_std_m =
        static_cast<float>(std::max(s->horizontal_accuracy_m, s->vertical_accuracy_m));
    m.velocity_std_mps = static_cast<float>(s->speed_accuracy_mps);
    m.fix_type = static_cast<uint8_t>(
        s->fix_type == sensors::GnssFixType::kNoFix ? 0 : static_cast<int>(s->fix_type));
    m.satellites_used = s->satellites_used;
    gnss_pub_.publish(m);
  }
  baro_->set_offset_m(faults_.baro_offset_m);
  if (auto s = baro_->update(tr)) {
    msg::SensorBaro m{};
    m.timestamp = t_us;
    m.timestamp_sample = s->timestamp_us;
    m.altitude_m = static_cast<float>(s->altitude_m);
    m.pressure_pa = static_cast<float>(s->pressure_pa);
    m.temperature_c = 15.0f;
    baro_pub_.publish(m);
  }
  if (auto s = mag_->update(tr)) {
    msg::SensorMag m{};
    m.timestamp = t_us;
    m.timestamp_sample = s->timestamp_us;
    const Eigen::Vector3d field = disturbed_field_gauss(s->field_b_gauss, tr.attitude_b_to_ned);
    for (int i = 0; i < 3; ++i) m.field_gauss[i] = static_cast<float>(field[i]);
    mag_pub_.publish(m);
  }
  update_battery(t_us);
  if (pitot_) {
    const double air_x = (tr.attitude_b_to_ned.conjugate() * (tr.velocity_ned_mps - wind_ned_)).x();
    if (auto s = pitot_->update(t_us, air_x, faults_.pitot)) {
      msg::SensorAirspeed m{};
      m.timestamp = t_us;
      m.timestamp_sample = s->timestamp_us;
      m.differential_pressure_pa = static_cast<float>(s->differential_pressure_pa);
      m.indicated_airspeed_mps = static_cast<float>(s->indicated_airspeed_mps);
      airspeed_pub_.publish(m);
    }
  }
}

void SitlVehicle::update_battery(uint64_t t_us) {
  const PlantOutputs& o = plant_->outputs();
  double motors_w = 0.0;
  for (int i = 0; i < kNumMotors; ++i)
    motors_w += battery::rotor_power_w(o.motor_thrust_n[i], cfg_.rotor_power);
  if (t_us > battery_drawn_us_)
    battery_->draw(motors_w, static_cast<double>(t_us - battery_drawn_us_) * 1e-6);
  battery_drawn_us_ = t_us;
  if (t_us < next_battery_us_) return;
  next_battery_us_ = t_us + 100000;  // 10 Hz, as a power module reports
  msg::BatteryStatus b{};
  b.timestamp = t_us;
  b.voltage_v = static_cast<float>(battery_->voltage_v());
  b.current_a = static_cast<float>(battery_->current_a());
  b.discharged_mah = static_cast<float>(battery_->discharged_mah());
  b.remaining = static_cast<float>(battery_->state_of_charge());
  b.capacity = static_cast<uint16_t>(std::min(65535.0, cfg_.battery.capacity_mah));
  b.cell_count = static_cast<uint8_t>(cfg_.battery.cells);
  b.connected = true;
  battery_pub_.publish(b);
}

void SitlVehicle::apply_actuators(uint64_t t_us) {
  msg::DshotFrames f{};
  if (dshot_sub_.update(&f)) {
    ++stats_.dshot_frames;
    for (int i = 0; i < kNumMotors; ++i) {
      const auto d = dshot::decode_frame(f.frame[i]);
      if (!d) {
        ++stats_.dshot_bad_crc;  // hold the last good command
        continue;
      }
      throttle_[i] = dshot::value_to_throttle(d->value);
      last_valid_frame_us_[i] = t_us;
    }
  }
  const uint64_t timeout_us = static_cast<uint64_t>(cfg_.dshot_timeout_s * 1e6);
  for (int i = 0; i < kNumMotors; ++i) {
    if (throttle_[i] > 0.0 && t_us - last_valid_frame_us_[i] > timeout_us) {
      throttle_[i] = 0.0;
      ++stats_.dshot_timeouts;
    }
  }
  plant_->set_motor_throttle(throttle_);
}

bool SitlVehicle::step() {
  const PlantOutputs& o = plant_->outputs();
  wind_ned_ = wind_->step(dt_s_, -plant_->state().position_ned_m.z(), o.air.airspeed_mps) +
              faults_.wind_offset_ned_mps;
  plant_->set_wind_ned(wind_ned_);
  ++stats_.steps;
  return plant_->step(dt_s_);
}

}  // namespace apflight::sitl
