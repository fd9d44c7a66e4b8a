// SPDX-License-Identifier: BSD-3-Clause
// baseline_control: the prior-based baseline controllers of the paper's benchmark, selected by
// CTL_CONTROLLER (2 = hf-mpc, 3 = cascaded-pid, 4 = linear-transition; otherwise idle, the mpc
// module flies). They run
// on the mpc queue at MPC_RATE_HZ, follow the same reference (the active trajectory in a mission,
// the commander's hold point otherwise) and publish mpc_command / mpc_status like the MPC, so the
// commander, the 400 Hz loop and the failsafes are the same for every controller.
//
// They are allowed to know the true airframe: the aerodynamic model file is handed over at
// start-up (StartContext::airframe_model_file) and loaded with the aero library.
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "aero/airframe_loader.hpp"
#include "apflight/msg/topics.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "cascaded_pid/cascaded_pid.hpp"
#include "flatness/flatness.hpp"
#include "hf_mpc/hf_mpc.hpp"
#include "linear_transition/linear_transition.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "trajectory_msg/controller_engagement.hpp"
#include "trajectory_msg/controller_topics.hpp"
#include "trajectory_msg/mission_trajectory.hpp"
#include "vehicle/vehicle_params.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::baseline_control {

namespace {

constexpr int kHfMpc = 2;
constexpr int kCascadedPid = 3;
constexpr int kLinearTransition = 4;  // missions; hold, take-off and landing fly cascaded-pid

// By file name (phi_theory.yaml, ma_bspline.yaml, lyu_global.json), else by trying each format.
std::unique_ptr<aero::AeroModel> load_model(const std::filesystem::path& file, std::string* err) {
  const std::string stem = file.stem().string();
  if (stem == "phi_theory") return aero::load_phi_theory(file, err);
  if (stem == "ma_bspline") return aero::load_ma_bspline(file, err);
  if (stem == "lyu_global") return aero::load_lyu_global(file, err);
  if (file.extension() == ".json") return aero::load_lyu_global(file, err);
  std::string e1;
  if (auto m = aero::load_phi_theory(file, &e1)) return m;
  return aero::load_ma_bspline(file, err);
}

double rate_max(param::Id id) {
  return param::get(id);
}

}  // namespace

class BaselineControlModule final : public module::Module, public wq::WorkItem {
 public:
  BaselineControlModule() : WorkItem("baseline_control", wq::QueueId::kMpc) {}
  const char* name() const override { return "baseline_control"; }

  bool start(const module::StartContext& ctx) override {
    controller_ = param::get_int(param::Id::CTL_CONTROLLER);
    if (controller_ != kHfMpc && controller_ != kCascadedPid && controller_ != kLinearTransition)
      return true;  // the mpc module flies
    if (ctx.airframe_model_file == nullptr || ctx.airframe_model_file[0] == '\0') {
      std::fprintf(stderr, "baseline_control: controller %d needs an airframe model file\n",
                   controller_);
      return false;
    }
    std::string err;
    model_ = load_model(ctx.airframe_model_file, &err);
    if (!model_) {
      std::fprintf(stderr, "baseline_control: %s\n", err.c_str());
      return false;
    }
    flat_cfg_ = flatness::FlatnessConfig{};
    flat_cfg_.phi.phi33 = param::get(param::Id::MPC_PHI33);
    const Eigen::Vector3d rates(rate_max(param::Id::MPC_OMX_MAX), rate_max(param::Id::MPC_OMY_MAX),
                                rate_max(param::Id::MPC_OMZ_MAX));
    const double thrust_max = 4.0 * vehicle::motor_curve().max_thrust_n / vehicle::mass_kg();
    if (controller_ == kHfMpc) {
      hf_mpc::HfMpcParams p;
      p.mass_kg = vehicle::mass_kg();
      p.q_position =
          Eigen::Vector3d(param::get(param::Id::MPC_QP_XY), param::get(param::Id::MPC_QP_XY),
                          param::get(param::Id::MPC_QP_Z));
      p.q_velocity.setConstant(param::get(param::Id::MPC_QV));
      p.q_attitude.setConstant(param::get(param::Id::BC_HF_Q_ATT));
      p.r_rate =
          Eigen::Vector3d(param::get(param::Id::BC_HF_R_RATE_X),
                          param::get(param::Id::BC_HF_R_RATE), param::get(param::Id::BC_HF_R_RATE));
      p.rate_max_radps = rates;
      p.thrust_acc_max_mps2 = thrust_max;
      p.horizon_s = param::get(param::Id::MPC_HORIZON);
      p.num_stages = param::get_int(param::Id::MPC_STAGES);
      p.qp.max_iterations = param::get_int(param::Id::MPC_QP_ITER);
      p.qp.tol_stationarity = p.qp.tol_equality = p.qp.tol_inequality = p.qp.tol_complementarity =
          1e-6;
      hf_.emplace(*model_, p, flat_cfg_);
      if (!hf_->params_valid()) {
        std::fprintf(stderr, "baseline_control: invalid hf-mpc parameters\n");
        return false;
      }
    } else {
      cascaded_pid::CascadedPidParams p;
      p.mass_kg = vehicle::mass_kg();
      p.kp_per_s2 =
          Eigen::Vector3d(param::get(param::Id::BC_KP_XY), param::get(param::Id::BC_KP_XY),
                          param::get(param::Id::BC_KP_Z));
      p.kd_per_s = Eigen::Vector3d(param::get(param::Id::BC_KD_XY), param::get(param::Id::BC_KD_XY),
                                   param::get(param::Id::BC_KD_Z));
      p.ki_per_s3.setConstant(param::get(param::Id::BC_KI));
      p.k_att_per_s =
          Eigen::Vector3d(param::get(param::Id::BC_K_ATT_X), param::get(param::Id::BC_K_ATT),
                          param::get(param::Id::BC_K_ATT));
      p.rate_max_radps = rates;
      p.thrust_acc_max_mps2 = thrust_max;
      if (!cascaded_pid::valid(p)) {
        std::fprintf(stderr, "baseline_control: invalid cascaded-pid parameters\n");
        return false;
      }
      pid_.emplace(*model_, p, flat_cfg_);
      if (controller_ == kLinearTransition) {
        linear_transition::LinearTransitionParams lp;
        lp.level_pitch_rad = param::get(param::Id::BC_LT_PITCH) * M_PI / 180.0;
        lp.k_att_per_s = p.k_att_per_s;
        lp.rate_max_radps = rates;
        lp.thrust_acc_max_mps2 = thrust_max;
        if (!linear_transition::valid(lp)) {
          std::fprintf(stderr, "baseline_control: invalid linear-transition parameters\n");
          return false;
        }
        lt_.emplace(lp);
      }
    }
    period_us_ = static_cast<uint64_t>(1e6 / param::get(param::Id::MPC_RATE_HZ));
    return ScheduleOnInterval(period_us_);
  }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "baseline_control: controller %d, %llu steps, %llu failures\n", controller_,
                 static_cast<unsigned long long>(steps_),
                 static_cast<unsigned long long>(failures_));
  }

 private:
  void Run() override {
    const uint64_t now = time::now_us();
    status_sub_.copy(&status_);
    update_trajectory();
    msg::VehicleState s{};
    const bool have_state = state_sub_.copy(&s) && trajectory_msg::state_usable(s, now);
    if (!trajectory_msg::controller_engaged(status_) || !have_state) {
      initialized_ = false;
      publish_status(now, have_state ? msg::MpcStatus::STATUS_OK : msg::MpcStatus::STATUS_NO_STATE);
      topics_.publish_invalid_command(now);
      return;
    }
    const Eigen::Vector3d p = msg::to_eigen(s.position_m);
    const Eigen::Vector3d v = msg::to_eigen(s.velocity_mps);
    const Eigen::Quaterniond q = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).normalized();
    msg::RateSetpoint rs{};
    const bool in_control = setpoint_sub_.copy(&rs) && rs.source == msg::RateSetpoint::SOURCE_MPC;
    if (!initialized_ || !in_control) {
      // Restart from the present (integrators, alpha continuity) while another controller flies.
      if (pid_) pid_->reset();
      if (lt_) lt_->reset();
      if (hf_) hf_->reset();
      if (!initialized_ && mission_.empty()) {
        // Hover heading facing the current belly-out direction: y_b = down x heading.
        const Eigen::Vector3d yb = q * Eigen::Vector3d::UnitY();
        if (std::hypot(yb.x(), yb.y()) > 1e-3) set_heading(std::atan2(yb.y(), yb.x()) - M_PI / 2);
      }
      initialized_ = true;
    }

    const uint64_t t0 = time::wall_ns();
    bool ok = false;
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();
    double thrust = 0.0;
    if (lt_ && mission_.active(status_)) {
      const double t = mission_.mission_time_s(status_, now);
      const trajectory::TrajectorySample r = reference(now, 0.0, p, true);
      const linear_transition::LinearTransitionOutput out =
          lt_->update(schedule_, t, p, v, q, r.position_m.z(), r.velocity_mps.z(),
                      static_cast<double>(period_us_) * 1e-6);
      ok = out.valid;
      rate = out.body_rate_radps;
      thrust = out.thrust_acc_mps2;
      ref_alpha_ = out.pitch_ref_rad;  // logged in the alpha field: the pitch reference
      ref_yb_ = linear_transition::attitude_of(out.pitch_ref_rad, schedule_.heading_rad).col(1);
    } else if (hf_) {
      const double dt = hf_->stage_dt_s();
      for (int k = 0; k <= hf_->num_stages(); ++k) {
        const trajectory::TrajectorySample r = reference(now, k * dt, p, k == 0);
        hf_mpc::FlatSample fs;
        fs.position_m = r.position_m;
        fs.velocity_mps = r.velocity_mps;
        fs.acceleration_mps2 = r.acceleration_mps2;
        fs.jerk_mps3 = r.jerk_mps3;
        hf_->set_reference(k, fs);
      }
      hf_mpc::HfMpcState st;
      st.position_m = p;
      st.velocity_mps = v;
      st.attitude = q;
      hf_mpc::HfMpcOutput out;
      ok = hf_mpc::usable(hf_->solve(st, &out));
      rate = out.body_rate_radps;
      thrust = out.thrust_acc_mps2;
      ref_alpha_ = out.alpha_ref_rad;
      ref_yb_ = out.attitude_ref.col(1);
    } else {
      constexpr double kFeedForwardDt = 0.02;
      const trajectory::TrajectorySample r0 = reference(now, 0.0, p, true);
      const trajectory::TrajectorySample r1 = reference(now, kFeedForwardDt, p, false);
      cascaded_pid::ReferenceSample a, b;
      a.position_m = r0.position_m, a.velocity_mps = r0.velocity_mps;
      a.acceleration_mps2 = r0.acceleration_mps2, a.jerk_mps3 = r0.jerk_mps3;
      b.position_m = r1.position_m, b.velocity_mps = r1.velocity_mps;
      b.acceleration_mps2 = r1.acceleration_mps2, b.jerk_mps3 = r1.jerk_mps3;
      cascaded_pid::VehicleState st;
      st.position_m = p;
      st.velocity_mps = v;
      st.attitude = q;
      const cascaded_pid::CascadedPidOutput out =
          pid_->update(st, a, b, kFeedForwardDt, static_cast<double>(period_us_) * 1e-6);
      ok = out.valid;
      rate = out.body_rate_radps;
      thrust = out.thrust_acc_mps2;
      ref_alpha_ = out.alpha_sp_rad;
      ref_yb_ = out.attitude_sp.col(1);
    }
    const uint64_t t1 = time::wall_ns();
    ++steps_;
    if (!ok) ++failures_;
    topics_.publish(
        trajectory_msg::ControllerTopics::command(now, s.timestamp_sample, ok, rate, thrust));
    publish_status(now, ok ? msg::MpcStatus::STATUS_OK : msg::MpcStatus::STATUS_FAILED);
    publish_reference(now);
    msg::MpcTiming tm{};
    tm.timestamp = now;
    tm.feedback_us = tm.total_us = static_cast<float>(static_cast<double>(t1 - t0) * 1e-3);
    topics_.publish(tm);
  }

  void set_heading(double heading_rad) {
    flat_cfg_.hover_heading_rad = heading_rad;
    if (pid_) pid_->set_hover_heading(heading_rad);
    if (hf_) hf_->set_hover_heading(heading_rad);
  }

  void update_trajectory() {
    msg::Trajectory m{};
    if (!trajectory_sub_.update(&m) || !mission_.take(m)) return;
    double heading_rad = 0.0;  // hover heading: the direction the trajectory departs in
    if (mission_.departure_heading_rad(&heading_rad)) set_heading(heading_rad);
    const trajectory::PolyTrajectory& trajectory = mission_.trajectory();
    const trajectory::FlightPhaseTimes& phases = mission_.phases();
    // linear-transition: the ramps span the planned transitions (moving above 0.5 m/s).
    const double T = trajectory.total_duration_s();
    schedule_ = linear_transition::TransitionSchedule{};
    schedule_.forward_start_s = schedule_.backward_end_s = -1.0;
    for (double tt = 0.0; tt <= T; tt += 0.01) {
      if (trajectory.velocity(tt).norm() < 0.5) continue;
      if (schedule_.forward_start_s < 0.0) schedule_.forward_start_s = tt;
      schedule_.backward_end_s = tt;
    }
    schedule_.forward_end_s = phases.forward_end_s;
    schedule_.backward_start_s = phases.backward_start_s;
    const Eigen::Vector3d v_level =
        trajectory.velocity(0.5 * (phases.forward_end_s + phases.backward_start_s));
    schedule_.heading_rad = std::atan2(v_level.y(), v_level.x());
  }

  // The reference dt_s after now: the trajectory in a mission (at rest after its end), else the
  // hold point (the current position during take-off and landing).
  trajectory::TrajectorySample reference(uint64_t now, double dt_s, const Eigen::Vector3d& p,
                                         bool record) {
    trajectory::TrajectorySample r;
    if (mission_.active(status_)) {
      const double t = mission_.mission_time_s(status_, now) + dt_s;
      const double T = mission_.trajectory().total_duration_s();
      r = mission_.trajectory().sample(std::clamp(t, 0.0, T));
      if (t > T) r.velocity_mps.setZero(), r.acceleration_mps2.setZero(), r.jerk_mps3.setZero();
      if (record) ref_t_ = t;
    } else {
      r.position_m = trajectory_msg::hold_point_m(status_, p);
      if (record) ref_t_ = -1.0;
    }
    if (record) ref_ = r;
    return r;
  }

  void publish_status(uint64_t now, uint8_t status) {
    msg::MpcStatus m{};
    m.timestamp = now;
    m.status = status;
    topics_.publish_status(m);
  }

  void publish_reference(uint64_t now) {
    topics_.publish_reference(now, ref_t_, ref_.position_m, ref_.velocity_mps,
                              ref_.acceleration_mps2, ref_yb_, ref_alpha_,
                              mission_.phase_at(ref_t_));
  }

  int controller_ = 0;
  std::unique_ptr<aero::AeroModel> model_;
  std::optional<hf_mpc::HfMpc> hf_;
  std::optional<cascaded_pid::CascadedPid> pid_;
  std::optional<linear_transition::LinearTransition> lt_;
  linear_transition::TransitionSchedule schedule_;
  flatness::FlatnessConfig flat_cfg_;
  trajectory_msg::MissionTrajectory mission_;
  uint64_t period_us_ = 20000;
  uint64_t steps_ = 0, failures_ = 0;
  bool initialized_ = false;
  trajectory::TrajectorySample ref_;
  Eigen::Vector3d ref_yb_ = Eigen::Vector3d::UnitY();
  double ref_alpha_ = 0.0, ref_t_ = -1.0;
  msg::CommanderStatus status_{};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Subscription<msg::RateSetpoint> setpoint_sub_{0};
  bus::Subscription<msg::Trajectory> trajectory_sub_{0};
  trajectory_msg::ControllerTopics topics_;
};

}  // namespace apflight::baseline_control

APFLIGHT_MODULE(baseline_control, apflight::baseline_control::BaselineControlModule)
