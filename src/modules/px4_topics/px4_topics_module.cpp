// SPDX-License-Identifier: BSD-3-Clause
// px4_topics: republishes the project's topics as PX4's (px4_convert.hpp) for the logger, from
// the lowest-priority queue, so that a flight log opens in PX4's tools. Every source message
// gives one PX4 message with the same timestamp; the logger's profile sets the logged rates.
#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "px4_topics/px4_convert.hpp"
#include "vehicle/vehicle_params.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::px4_topics {

class Px4TopicsModule final : public module::Module, public wq::WorkItem {
 public:
  static constexpr uint32_t kPollIntervalUs = 2500;  // 400 Hz: every vehicle_state sample

  Px4TopicsModule() : WorkItem("px4_topics", wq::QueueId::kLogger) {}
  const char* name() const override { return "px4_topics"; }

  bool start(const module::StartContext&) override {
    home_.projection = geo::LocalProjection(param::get(param::Id::PX4_HOME_LAT_DEG),
                                            param::get(param::Id::PX4_HOME_LON_DEG));
    home_.alt_msl_m = param::get(param::Id::PX4_HOME_ALT_M);
    max_motor_thrust_n_ = vehicle::motor_curve().max_thrust_n;
    return ScheduleOnInterval(kPollIntervalUs);
  }
  void stop() override { ScheduleClear(); }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "px4_topics: %llu messages\n", static_cast<unsigned long long>(published_));
  }

 private:
  void Run() override {
    const double max_total_n = 4.0 * max_motor_thrust_n_;
    msg::VehicleState s{};
    while (state_sub_.update(&s)) {
      if (ref_timestamp_us_ == 0 && s.position_valid) ref_timestamp_us_ = s.timestamp;
      count(local_position_pub_.publish(local_position(s, home_, ref_timestamp_us_)));
      count(attitude_pub_.publish(attitude(s)));
      count(angular_velocity_pub_.publish(angular_velocity(s)));
    }
    msg::RateSetpoint r{};
    while (rate_sub_.update(&r)) count(rates_pub_.publish(rates_setpoint(r, max_total_n)));
    msg::MpcCommand c{};
    while (mpc_sub_.update(&c)) {
      if (c.valid) count(attitude_sp_pub_.publish(attitude_setpoint(c, max_total_n)));
    }
    msg::SensorGnss g{};
    while (gnss_sub_.update(&g)) count(gps_pub_.publish(gps_position(g, home_)));
    msg::MotorThrust m{};
    while (motor_sub_.update(&m))
      count(motors_pub_.publish(actuator_motors(m, max_motor_thrust_n_)));
    publish_status();
  }

  // On every commander_status and whenever the VTOL state changes with the reference phase.
  void publish_status() {
    bool changed = false;
    msg::TrajectoryReference ref{};
    while (reference_sub_.update(&ref)) {
      reference_ = ref;
      changed = true;
      count(position_sp_pub_.publish(local_position_setpoint(ref)));
    }
    msg::CommanderStatus c{};
    bool status_new = false;
    while (commander_sub_.update(&c)) {
      commander_ = c;
      status_new = have_commander_ = true;
    }
    if (!have_commander_) return;
    const VtolState v =
        vtol_state(commander_.nav_state, reference_.time_s >= 0.0, reference_.phase);
    changed = changed && (v.vehicle_type != vtol_.vehicle_type ||
                          v.in_transition_mode != vtol_.in_transition_mode ||
                          v.in_transition_to_fw != vtol_.in_transition_to_fw);
    if (!status_new && !changed) return;
    vtol_ = v;
    msg::CommanderStatus stamped = commander_;
    if (!status_new) stamped.timestamp = reference_.timestamp;  // the VTOL state changed then
    count(status_pub_.publish(status_.convert(stamped, vtol_)));
  }

  void count(bool published) { published_ += published ? 1 : 0; }

  Home home_;
  double max_motor_thrust_n_ = 0.0;
  uint64_t ref_timestamp_us_ = 0;
  uint64_t published_ = 0;
  msg::TrajectoryReference reference_{};
  msg::CommanderStatus commander_{};
  bool have_commander_ = false;
  VtolState vtol_{};
  StatusConverter status_;
  bus::Subscription<msg::VehicleState> state_sub_;
  bus::Subscription<msg::RateSetpoint> rate_sub_;
  bus::Subscription<msg::MpcCommand> mpc_sub_;
  bus::Subscription<msg::SensorGnss> gnss_sub_;
  bus::Subscription<msg::MotorThrust> motor_sub_;
  bus::Subscription<msg::CommanderStatus> commander_sub_;
  bus::Subscription<msg::TrajectoryReference> reference_sub_;
  bus::Publication<msg::VehicleLocalPosition> local_position_pub_{0};
  bus::Publication<msg::VehicleAttitude> attitude_pub_{0};
  bus::Publication<msg::VehicleAngularVelocity> angular_velocity_pub_{0};
  bus::Publication<msg::VehicleRatesSetpoint> rates_pub_{0};
  bus::Publication<msg::VehicleAttitudeSetpoint> attitude_sp_pub_{0};
  bus::Publication<msg::VehicleLocalPositionSetpoint> position_sp_pub_{0};
  bus::Publication<msg::VehicleGpsPosition> gps_pub_{0};
  bus::Publication<msg::ActuatorMotors> motors_pub_{0};
  bus::Publication<msg::VehicleStatus> status_pub_{0};
};

}  // namespace apflight::px4_topics

APFLIGHT_MODULE(px4_topics, apflight::px4_topics::Px4TopicsModule)
