// SPDX-License-Identifier: BSD-3-Clause
// rate_control: the 400 Hz inner loop on the rate_ctrl queue, run on every vehicle_state
// (one per IMU sample). Tracks the MPC's body-rate and thrust-axis acceleration commands;
// falls back to the nose-up hover controller when they are stale or the commander asks for
// hover (take-off, landing, MPC failure). Publishes motor_thrust and rate_setpoint.
#include <cmath>

#include "apflight/msg/topics.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "mixer/mixer.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "rate_control/hover_controller.hpp"
#include "rate_control/moment_observer.hpp"
#include "rate_control/rate_controller.hpp"
#include "rate_control/thrust_controller.hpp"
#include "time/clock.hpp"
#include "vehicle/vehicle_params.hpp"
#include "work_queue/work_queue.hpp"
#include "work_queue_status/thread_options.hpp"

namespace apflight::rate_control_module {

using msg::CommanderStatus;

class RateControlModule final : public module::Module, public wq::WorkItem {
 public:
  RateControlModule() : WorkItem("rate_control", wq::QueueId::kRateCtrl) {}
  const char* name() const override { return "rate_control"; }

  bool start(const module::StartContext&) override {
    rate_control::RateControlConfig rc;
    rc.kp_per_s.setConstant(param::get(param::Id::RC_KP));
    rc.ki_per_s2.setConstant(param::get(param::Id::RC_KI));
    rc.kd.setConstant(param::get(param::Id::RC_KD));
    rc.integrator_limit_rad_s2.setConstant(param::get(param::Id::RC_I_LIM));
    rc.max_angular_accel_rad_s2.setConstant(param::get(param::Id::RC_ACC_MAX));
    rc.inertia_kg_m2 = vehicle::inertia_diag_kgm2();
    rc.motor_time_constant_s = vehicle::motor_time_constant_s();
    rate_control::ThrustControlConfig tc;
    tc.mass_kg = vehicle::mass_kg();
    tc.kp = param::get(param::Id::RC_THR_KP);
    tc.ki_per_s = param::get(param::Id::RC_THR_KI);
    tc.max_thrust_n = 4.0 * vehicle::motor_curve().max_thrust_n;
    rate_control::HoverControlConfig hc;
    hc.horizontal_damping_per_s = param::get(param::Id::RC_HOV_DAMP);
    hc.horizontal_position_gain_per_s = param::get(param::Id::RC_HOV_POS);
    hc.horizontal_speed_ki_per_s2 = param::get(param::Id::RC_HOV_VI);
    hc.max_horizontal_speed_mps = param::get(param::Id::RC_HOV_VMAX);
    hc.max_tilt_rad = param::get(param::Id::RC_HOV_TILT);
    near_ground_height_m_ = param::get(param::Id::RC_HOV_GND_H);
    rate_control::MomentObserverConfig oc;
    oc.cutoff_hz = param::get(param::Id::RC_DOB_HZ);
    oc.limit_nm.setConstant(param::get(param::Id::RC_DOB_LIM));
    oc.inertia_kg_m2 = rc.inertia_kg_m2;
    oc.motor_time_constant_s = rc.motor_time_constant_s;
    oc.sample_rate_hz = rc.sample_rate_hz;
    mixer::MixerConfig mc;
    mc.d_y_m = vehicle::arm_y_m();
    mc.d_z_m = vehicle::arm_z_m();
    mc.c_m_m = vehicle::torque_coefficient_m();
    mc.max_thrust_n = vehicle::motor_curve().max_thrust_n;
    mc.min_thrust_n = vehicle::idle_thrust_n();
    mixer_cfg_ = mc;
    mpc_timeout_us_ = static_cast<uint64_t>(param::get(param::Id::COM_MPC_TOUT) * 1e6);
    if (!rate_.configure(rc) || !thrust_.configure(tc) || !hover_.configure(hc) ||
        !mixer_.configure(mc) || !observer_.configure(oc)) {
      std::fprintf(stderr, "rate_control: invalid configuration\n");
      return false;
    }
    set_nominal_interval_us(work_queue_status::inner_loop_period_us());  // one run per IMU sample
    return ScheduleOnPublish(bus::topic_storage<msg::VehicleState>(), 0);
  }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "rate_control: %llu fallback cycles, %llu invalid inputs\n",
                 static_cast<unsigned long long>(fallback_cycles_),
                 static_cast<unsigned long long>(invalid_inputs_));
  }

 private:
  enum class Mode { kOff, kIdle, kHover, kMpc };

  // The rate and thrust-axis acceleration the loop tracks this cycle, and who set them.
  struct Setpoint {
    Eigen::Vector3d rate_sp_rad_s = Eigen::Vector3d::Zero();
    double thrust_acc_sp_mps2 = 0.0;
    uint8_t source = msg::RateSetpoint::SOURCE_IDLE;
  };

  // What the mixer made of it.
  struct Actuation {
    mixer::MixerOutput mix{};
    Eigen::Vector3d moment_nm = Eigen::Vector3d::Zero();
    double thrust_n = 0.0;
  };

  void Run() override {
    msg::VehicleState s{};
    if (!state_sub_.update(&s)) return;
    status_sub_.copy(&status_);
    const uint64_t now = time::now_us();
    const bool have_cmd = mpc_sub_.copy(&cmd_);
    const bool mpc_fresh =
        have_cmd && cmd_.valid && time::age_us(cmd_.timestamp, now) <= mpc_timeout_us_;
    bool fallback = false;
    const Mode mode = select_mode(mpc_fresh, &fallback);
    const Setpoint sp = setpoint(mode, fallback, s);
    const bool active = mode == Mode::kHover || mode == Mode::kMpc;
    const Actuation act = active ? track(sp, s) : idle(mode);
    last_mode_ = mode;
    motor_moment_nm_ = act.mix.achieved.tail<3>();
    publish_motor_thrust(now, act.mix, mode, fallback);
    publish_rate_setpoint(now, sp, act, active);
  }

  // The commander's control source; MPC commands that are stale fall back to hover.
  Mode select_mode(bool mpc_fresh, bool* fallback) const {
    switch (status_.control_source) {
      case CommanderStatus::CONTROL_MOTORS_OFF: return Mode::kOff;
      case CommanderStatus::CONTROL_IDLE: return Mode::kIdle;
      case CommanderStatus::CONTROL_HOVER: return Mode::kHover;
      case CommanderStatus::CONTROL_MPC:
        *fallback = !mpc_fresh;
        return mpc_fresh ? Mode::kMpc : Mode::kHover;
      default: return Mode::kOff;
    }
  }

  Setpoint setpoint(Mode mode, bool fallback, const msg::VehicleState& s) {
    Setpoint sp;
    if (mode == Mode::kHover) {
      const Eigen::Quaterniond q(s.q[0], s.q[1], s.q[2], s.q[3]);
      if (last_mode_ != Mode::kHover) hover_.reset(q.normalized(), s.position_m[2]);
      rate_control::HoverInput hi;
      hi.attitude = q;
      hi.velocity_ned_mps = msg::to_eigen(s.velocity_mps);
      hi.position_down_m = s.position_m[2];
      if (s.position_valid) hi.position_ne_m = Eigen::Vector2d(s.position_m[0], s.position_m[1]);
      hi.mode = status_.vertical_mode == CommanderStatus::VERTICAL_SPEED
                    ? rate_control::VerticalMode::kVerticalSpeed
                    : rate_control::VerticalMode::kHoldAltitude;
      hi.vertical_speed_down_sp_mps = static_cast<double>(status_.vertical_speed_down_mps);
      hi.near_ground = status_.nav_state == CommanderStatus::NAV_LAND && in_ground_band(s);
      const rate_control::HoverOutput ho = hover_.update(hi);
      sp.rate_sp_rad_s = ho.rate_sp_rad_s;
      sp.thrust_acc_sp_mps2 = ho.thrust_accel_sp_mps2;
      sp.source = fallback ? msg::RateSetpoint::SOURCE_HOVER_FALLBACK
                           : msg::RateSetpoint::SOURCE_TAKEOFF_LAND;
      if (fallback) ++fallback_cycles_;
    } else if (mode == Mode::kMpc) {
      sp.rate_sp_rad_s = msg::to_eigen(cmd_.angular_velocity_radps);
      sp.thrust_acc_sp_mps2 = cmd_.thrust_acc_mps2;
      sp.source = msg::RateSetpoint::SOURCE_MPC;
    }
    return sp;
  }

  // Hover or MPC: rate and thrust loops, moment observer, mixer.
  Actuation track(const Setpoint& sp, const msg::VehicleState& s) {
    const Eigen::Vector3d rate = msg::to_eigen(s.angular_velocity_radps);
    if (last_mode_ != Mode::kHover && last_mode_ != Mode::kMpc) {
      rate_.reset();
      observer_.reset();
      thrust_.reset(s.specific_force_mps2[0]);
    }
    rate_control::RateControlInput ri;
    ri.rate_sp_rad_s = sp.rate_sp_rad_s;
    ri.rate_rad_s = rate;
    ri.saturation = saturation_;
    // Near the ground in take-off and landing the observer is held at zero: a vehicle resting
    // on its tail does not turn, so the moment it would learn is the ground's reaction, which
    // disappears at lift-off (measured: -1.5 N m after a touchdown).
    const bool near_ground = (status_.nav_state == CommanderStatus::NAV_TAKEOFF ||
                              status_.nav_state == CommanderStatus::NAV_LAND) &&
                             in_ground_band(s);
    if (near_ground) observer_.reset();
    ri.external_moment_nm =
        near_ground ? Eigen::Vector3d::Zero() : observer_.update(rate, motor_moment_nm_);
    const rate_control::RateControlOutput ro = rate_.update(ri);
    rate_control::ThrustControlInput ti;
    ti.thrust_accel_sp_mps2 = sp.thrust_acc_sp_mps2;
    ti.specific_force_x_mps2 = s.specific_force_mps2[0];
    ti.saturation = saturation_;
    const rate_control::ThrustControlOutput to = thrust_.update(ti);
    if (ro.input_invalid || to.input_invalid) ++invalid_inputs_;
    Actuation act;
    act.moment_nm = ro.moment_nm;
    act.thrust_n = to.thrust_n;
    act.mix = mixer_.mix(
        mixer::Wrench(act.thrust_n, act.moment_nm.x(), act.moment_nm.y(), act.moment_nm.z()));
    saturation_ = act.mix.saturation;
    return act;
  }

  // Motors off or idling: no loop runs, every motor at the same thrust.
  Actuation idle(Mode mode) {
    saturation_ = {};
    Actuation act;
    act.mix.thrust_n.setConstant(mode == Mode::kIdle ? mixer_cfg_.min_thrust_n : 0.0);
    act.mix.achieved = mixer_.effectiveness() * act.mix.thrust_n;
    return act;
  }

  void publish_motor_thrust(uint64_t now, const mixer::MixerOutput& out, Mode mode, bool fallback) {
    msg::MotorThrust am{};
    am.timestamp = now;
    for (int i = 0; i < 4; ++i) {
      am.thrust_n[i] = static_cast<float>(out.thrust_n[i]);
      am.wrench_achieved[i] = static_cast<float>(out.achieved[i]);
    }
    am.saturation_mask =
        static_cast<uint8_t>((out.saturation.upper[0] || out.saturation.lower[0] ? 1 : 0) |
                             (out.saturation.upper[1] || out.saturation.lower[1] ? 2 : 0) |
                             (out.saturation.upper[2] || out.saturation.lower[2] ? 4 : 0) |
                             (out.saturation.upper[3] || out.saturation.lower[3] ? 8 : 0));
    am.armed = mode != Mode::kOff;
    am.fallback_active = fallback;
    motors_pub_.publish(am);
  }

  void publish_rate_setpoint(uint64_t now, const Setpoint& sp, const Actuation& act, bool active) {
    msg::RateSetpoint rs{};
    rs.timestamp = now;
    for (int i = 0; i < 3; ++i) {
      rs.angular_velocity_radps[i] = static_cast<float>(sp.rate_sp_rad_s[i]);
      rs.moment_nm[i] = static_cast<float>(act.moment_nm[i]);
      rs.external_moment_nm[i] = static_cast<float>(active ? observer_.estimate()[i] : 0.0);
    }
    rs.thrust_n = static_cast<float>(act.thrust_n);
    rs.thrust_acc_mps2 = static_cast<float>(sp.thrust_acc_sp_mps2);
    rs.source = sp.source;
    setpoint_pub_.publish(rs);
  }

  // Within RC_HOV_GND_H above the take-off point (the hover controller's landing flare and the
  // moment observer's ground hold use the same band).
  bool in_ground_band(const msg::VehicleState& s) const {
    return static_cast<double>(status_.home_down_m) - s.position_m[2] < near_ground_height_m_;
  }

  rate_control::RateController rate_;
  rate_control::ThrustController thrust_;
  rate_control::HoverController hover_;
  double near_ground_height_m_ = 1.0;
  mixer::Mixer mixer_;
  mixer::MixerConfig mixer_cfg_;
  mixer::SaturationFlags saturation_{};
  rate_control::MomentObserver observer_;
  Eigen::Vector3d motor_moment_nm_ = Eigen::Vector3d::Zero();  // achieved by the last mix
  uint64_t mpc_timeout_us_ = 60000;
  Mode last_mode_ = Mode::kOff;
  uint64_t fallback_cycles_ = 0;
  uint64_t invalid_inputs_ = 0;
  msg::CommanderStatus status_{};
  msg::MpcCommand cmd_{};
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
  bus::Subscription<msg::MpcCommand> mpc_sub_{0};
  bus::Publication<msg::MotorThrust> motors_pub_{0};
  bus::Publication<msg::RateSetpoint> setpoint_pub_{0};
};

}  // namespace apflight::rate_control_module

APFLIGHT_MODULE(rate_control, apflight::rate_control_module::RateControlModule)
