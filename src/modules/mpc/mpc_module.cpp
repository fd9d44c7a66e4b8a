// SPDX-License-Identifier: BSD-3-Clause
// mpc: the aerodynamic-prior-free NMPC on the mpc queue (50 Hz). Samples the active
// trajectory through the flatness map into per-stage references (p, v, y_b), runs one SQP
// real-time iteration (feedback now, preparation for the next cycle right after), and
// publishes the next-stage body rate and thrust acceleration for the 400 Hz loop.
//
// With a wind estimate (wind_estimate.model_wind_ned_mps, zero until it is in use) the prediction
// model's aerodynamics and the reference attitude are air-relative: the vehicle is coordinated
// with the air, not with its ground track.
//
// Outside a mission it tracks a hold reference (the commander's hold point, or the current
// position during take-off and landing, when the hover controller flies) so that its
// solution is warm when it takes over.
//
// Failure injection (SITL fault tests, PX4's SYS_FAILURE_EN pattern): with SYS_FAILURE_EN set,
// vehicle_command CMD_INJECT_FAILURE (unit MPC) makes the next N solves report failure
// (FAILURE_TYPE_FAIL) or overrun their deadline, publishing nothing (FAILURE_TYPE_SLOW). The
// injection sits at the module's boundary: the solver library is untouched.
#include <algorithm>
#include <cmath>

#include "aero_estimator/angle_of_attack.hpp"
#include "aero_estimator/cz_slope_estimator.hpp"
#include "aero_estimator/low_speed_disturbance.hpp"
#include "apflight/msg/topics.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "constants/constants.hpp"
#include "flatness/flatness.hpp"
#include "module/module.hpp"
#include "mpc/tailsitter_mpc.hpp"
#include "mpc/trajectory_reference.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "trajectory_msg/controller_engagement.hpp"
#include "trajectory_msg/controller_topics.hpp"
#include "trajectory_msg/mission_trajectory.hpp"
#include "vehicle/vehicle_params.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::mpc_module {

namespace {

mpc::MpcParams params_from_board() {
  mpc::MpcParams p;
  p.model.mass_kg = vehicle::mass_kg();
  p.model.inertia_kgm2 = vehicle::inertia_diag_kgm2();
  p.model.arm_y_m = vehicle::arm_y_m();
  p.model.arm_z_m = vehicle::arm_z_m();
  p.model.torque_coeff_m = vehicle::torque_coefficient_m();
  p.model.cz_alpha_gain_per_m_rad = param::get(param::Id::MPC_KAPPA);
  p.weights.position =
      Eigen::Vector3d(param::get(param::Id::MPC_QP_XY), param::get(param::Id::MPC_QP_XY),
                      param::get(param::Id::MPC_QP_Z));
  p.weights.velocity.setConstant(param::get(param::Id::MPC_QV));
  p.weights.lateral_axis =
      Eigen::Vector3d(param::get(param::Id::MPC_QYB_XY), param::get(param::Id::MPC_QYB_XY),
                      param::get(param::Id::MPC_QYB_Z));
  p.weights.thrust_rate = param::get(param::Id::MPC_R);
  p.limits.body_rate_max_radps =
      Eigen::Vector3d(param::get(param::Id::MPC_OMX_MAX), param::get(param::Id::MPC_OMY_MAX),
                      param::get(param::Id::MPC_OMZ_MAX));
  p.limits.motor_thrust_min_n = vehicle::idle_thrust_n();
  p.limits.motor_thrust_max_n = vehicle::motor_curve().max_thrust_n;
  p.limits.thrust_rate_max_mps3 = param::get(param::Id::MPC_U_MAX);
  p.horizon_s = param::get(param::Id::MPC_HORIZON);
  p.num_stages = param::get_int(param::Id::MPC_STAGES);
  p.shift_stages = param::get_int(param::Id::MPC_SHIFT);
  p.qp.max_iterations = param::get_int(param::Id::MPC_QP_ITER);
  p.qp.warm_start_dual_mu = param::get(param::Id::MPC_QP_WS_MU);
  p.control_period_s = 1.0 / param::get(param::Id::MPC_RATE_HZ);
  return p;
}

Eigen::Vector3d horizontal_unit(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d h(v.x(), v.y(), 0.0);
  return h.norm() > 1e-3 ? Eigen::Vector3d(h / h.norm()) : fallback;
}

}  // namespace

class MpcModule final : public module::Module, public wq::WorkItem {
 public:
  MpcModule() : WorkItem("mpc", wq::QueueId::kMpc), mpc_(params_from_board()) {}
  const char* name() const override { return "mpc"; }

  bool start(const module::StartContext&) override {
    // CTL_CONTROLLER: 0 ap-mpc, 1 phi-mpc (this module); other values: a baseline flies instead.
    const int32_t controller = param::get_int(param::Id::CTL_CONTROLLER);
    if (controller != 0 && controller != 1) return true;
    cz_from_phi_model_ = controller == 1;
    aero_estimator::LowSpeedDisturbanceParams dp;
    dp.sample_period_s = 1.0 / param::get(param::Id::MPC_RATE_HZ);
    dp.time_constant_s = param::get(param::Id::MPC_DIST_TAU);
    dp.gain = param::get(param::Id::MPC_DIST_GAIN);
    dp.full_speed_mps = param::get(param::Id::MPC_DIST_V1);
    dp.zero_speed_mps = param::get(param::Id::MPC_DIST_V2);
    dp.max_accel_mps2 = param::get(param::Id::MPC_DIST_MAX);
    disturbance_ = aero_estimator::LowSpeedDisturbance(dp);
    if (!disturbance_.params_valid()) {
      std::fprintf(stderr, "mpc: invalid MPC_DIST_* parameters\n");
      return false;
    }
    // phi-mpc keeps the constant kappa: its c_z comes from the prior, not from the measurements.
    kappa_from_slope_ = param::get_bool(param::Id::MPC_KAPPA_EST) && !cz_from_phi_model_;
    kappa_curve_on_ = kappa_from_slope_ && param::get_bool(param::Id::MPC_KAPPA_CRV);
    kappa_schedule_.fallback_per_m_rad = param::get(param::Id::MPC_KAPPA);
    kappa_schedule_.scale = param::get(param::Id::MPC_KAPPA_SCL);
    kappa_schedule_.most_negative_per_m_rad = param::get(param::Id::MPC_KAPPA_LO);
    kappa_schedule_.least_negative_per_m_rad = param::get(param::Id::MPC_KAPPA_HI);
    if (!aero_estimator::valid(kappa_schedule_)) {
      std::fprintf(stderr, "mpc: invalid MPC_KAPPA_* parameters (need LO <= HI)\n");
      return false;
    }
    // Parameters may have changed since static construction (board file, overrides).
    if (!mpc_.configure(params_from_board())) {
      std::fprintf(stderr, "mpc: invalid MPC parameters\n");
      return false;
    }
    period_us_ = static_cast<uint64_t>(1e6 / param::get(param::Id::MPC_RATE_HZ));
    standby_div_ = static_cast<uint32_t>(param::get_int(param::Id::MPC_SBY_DIV));
    if (static_cast<double>(standby_div_ * period_us_) >=
        param::get(param::Id::COM_MPC_TOUT) * 1e6) {
      std::fprintf(stderr,
                   "mpc: MPC_SBY_DIV / MPC_RATE_HZ must be below COM_MPC_TOUT (the rate loop "
                   "would see a stale command at the hand-over)\n");
      return false;
    }
    flat_cfg_.phi = flatness::PhiCoefficients{};
    flat_cfg_.phi.phi33 = param::get(param::Id::MPC_PHI33);
    return ScheduleOnInterval(period_us_);
  }

  void print_status(std::FILE* out) const override {
    std::fprintf(
        out,
        "mpc: %llu solves, %llu failures, %llu injected overruns, %llu rejected trajectories\n",
        static_cast<unsigned long long>(solves_), static_cast<unsigned long long>(failures_),
        static_cast<unsigned long long>(overruns_),
        static_cast<unsigned long long>(rejected_trajectories_));
  }

 private:
  void Run() override {
    const uint64_t now = time::now_us();
    take_failure_injection();
    status_sub_.copy(&status_);
    update_trajectory();
    msg::VehicleState s{};
    const bool have_state = state_sub_.copy(&s) && trajectory_msg::state_usable(s, now);
    if (!trajectory_msg::controller_engaged(status_) || !have_state) {
      mpc_.reset();
      disturbance_.reset();
      prepared_for_us_ = 0;
      publish_status(now, have_state ? msg::MpcStatus::STATUS_OK : msg::MpcStatus::STATUS_NO_STATE,
                     nullptr);
      topics_.publish_invalid_command(now);
      return;
    }

    mpc::MpcState ms;
    ms.position_m = msg::to_eigen(s.position_m);
    ms.velocity_mps = msg::to_eigen(s.velocity_mps);
    ms.attitude = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).normalized();
    ms.body_rate_radps = msg::to_eigen(s.angular_velocity_radps);
    msg::AeroEstimate ae{};
    const bool have_aero = aero_sub_.copy(&ae) && ae.valid;
    ms.cz_per_m = have_aero && std::isfinite(ae.c_z_now) ? ae.c_z_now : 0.0;
    wind_ned_ = model_wind();
    mpc_.set_wind(wind_ned_);
    const Eigen::Vector3d air_velocity = ms.velocity_mps - wind_ned_;
    if (cz_from_phi_model_) ms.cz_per_m = phi_model_cz(ms.attitude, air_velocity);
    if (kappa_from_slope_) {
      aero_estimator::CzSlopeEstimate slope;
      slope.valid = have_aero && ae.cz_alpha_slope_valid;
      slope.slope_per_m_rad = ae.cz_alpha_slope_per_m_rad;
      mpc_.set_cz_alpha_gain(aero_estimator::mpc_kappa(slope, kappa_schedule_));
      if (kappa_curve_on_) mpc_.set_kappa_curve(kappa_curve(have_aero));
    }
    mpc_.set_external_acceleration(disturbance_.update(msg::to_eigen(s.specific_force_mps2),
                                                       ms.attitude, air_velocity, ms.cz_per_m));

    // Standby (the commander has another controller fly): the solution only has to be ready
    // for the hand-over, which restarts it from the allocator's thrusts (below), so it is
    // refreshed every standby_div_-th cycle; the estimators above run every cycle. An injected
    // failure is consumed one cycle at a time, as a real one would show every cycle.
    const bool injecting = injected_fail_cycles_ > 0 || injected_slow_cycles_ > 0;
    const bool standby = status_.control_source != msg::CommanderStatus::CONTROL_MPC && !injecting;
    const bool solve_now = !standby || standby_cycles_ % standby_div_ == 0;
    standby_cycles_ = standby ? standby_cycles_ + 1 : 0;  // cycles since standby began
    if (!solve_now) return;

    const uint64_t t0 = time::wall_ns();
    // f_c is not measured: while the MPC flies, it comes from its own previous solution (the
    // paper's choice). While another controller flies (take-off, landing, hover fallback), that
    // guess would drift open-loop, so the MPC restarts at every standby solve from the thrusts
    // the allocator actually commands; the hand-over then starts from the real f_c.
    msg::RateSetpoint rs{};
    const bool mpc_in_control =
        setpoint_sub_.copy(&rs) && rs.source == msg::RateSetpoint::SOURCE_MPC;
    if (!mpc_.initialized() || !mpc_in_control) {
      msg::MotorThrust am{};
      Eigen::Vector4d f = Eigen::Vector4d::Constant(vehicle::mass_kg() * kGravity_mps2 / 4.0);
      if (motors_sub_.copy(&am) && am.armed) f = msg::to_eigen(am.thrust_n).cast<double>();
      if (!mpc_.initialized())
        hold_yb_ =
            horizontal_unit(ms.attitude * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY());
      mpc_.initialize(ms, f);
      prepared_for_us_ = 0;
    }
    if (prepared_for_us_ != now) {
      set_references(now, ms);
      mpc_.prepare();
    }
    const uint64_t t1 = time::wall_ns();
    mpc::MpcOutput out;
    mpc::MpcStatus st = mpc_.feedback(ms, &out);
    const uint64_t t2 = time::wall_ns();
    ++solves_;
    if (injected_fail_cycles_ > 0) {
      --injected_fail_cycles_;
      st = mpc::MpcStatus::kQpFailed;  // the solution is discarded, as after a real QP failure
    }
    if (injected_slow_cycles_ > 0) {
      --injected_slow_cycles_;
      ++overruns_;  // the result would arrive after the next cycle's deadline: none this cycle
    } else {
      publish_command(now, s.timestamp_sample, st, out);
      publish_status(now, st, &out);
      publish_reference(now);
    }
    // Preparation phase for the next cycle, right after the feedback (real-time iteration).
    set_references(now + period_us_, ms);
    mpc_.prepare();
    prepared_for_us_ = now + period_us_;
    const uint64_t t3 = time::wall_ns();
    msg::MpcTiming tm{};
    tm.timestamp = now;
    tm.prepare_us = static_cast<float>(static_cast<double>((t1 - t0) + (t3 - t2)) * 1e-3);
    tm.feedback_us = static_cast<float>(static_cast<double>(t2 - t1) * 1e-3);
    tm.total_us = static_cast<float>(static_cast<double>(t3 - t0) * 1e-3);
    topics_.publish(tm);
  }

  void take_failure_injection() {
    msg::VehicleCommand c{};
    while (command_sub_.update(&c)) {
      if (c.command != msg::VehicleCommand::CMD_INJECT_FAILURE ||
          !param::get_bool(param::Id::SYS_FAILURE_EN) ||
          c.param[0] != msg::VehicleCommand::FAILURE_UNIT_MPC || !std::isfinite(c.param[2]))
        continue;
      const auto cycles = static_cast<uint32_t>(std::clamp(c.param[2], 0.0, 1e6));
      if (c.param[1] == msg::VehicleCommand::FAILURE_TYPE_FAIL) injected_fail_cycles_ = cycles;
      if (c.param[1] == msg::VehicleCommand::FAILURE_TYPE_SLOW) injected_slow_cycles_ = cycles;
    }
  }

  // The learnt slope curve as kappa per alpha (each entry scaled and clamped like the slope at
  // the current alpha); no curve (num_points 0) if it is missing or malformed.
  const mpc::KappaCurve& kappa_curve(bool have_aero) {
    kappa_curve_ = mpc::KappaCurve{};
    msg::CzSlopeCurve c{};
    if (!have_aero || !curve_sub_.copy(&c)) return kappa_curve_;
    const int n = c.num_bins;
    if (!(n >= 2 && n <= mpc::KappaCurve::kMaxPoints && std::isfinite(c.alpha_min_rad) &&
          std::isfinite(c.bin_width_rad) && c.bin_width_rad > 0.0))
      return kappa_curve_;
    for (int i = 0; i < n; ++i) {
      aero_estimator::CzSlopeEstimate e;
      e.valid = c.valid[i] != 0;
      e.slope_per_m_rad = static_cast<double>(c.slope_per_m_rad[i]);
      kappa_curve_.valid[static_cast<std::size_t>(i)] = e.valid && std::isfinite(e.slope_per_m_rad);
      kappa_curve_.kappa_per_m_rad[static_cast<std::size_t>(i)] =
          aero_estimator::mpc_kappa(e, kappa_schedule_);
    }
    kappa_curve_.alpha_min_rad = c.alpha_min_rad;
    kappa_curve_.step_rad = c.bin_width_rad;
    kappa_curve_.num_points = n;
    mpc::extend_to_nearest(&kappa_curve_);
    return kappa_curve_;
  }

  // The estimator's wind for the air-relative models; zero if it is missing, not finite or
  // beyond WND_MAX (it never reaches the model then).
  Eigen::Vector3d model_wind() {
    msg::WindEstimate w{};
    if (!wind_sub_.copy(&w)) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d v = msg::to_eigen(w.model_wind_ned_mps);
    if (!v.allFinite() || !(v.norm() <= param::get(param::Id::WND_MAX)))
      return Eigen::Vector3d::Zero();
    return v;
  }

  // phi-mpc: c_z of the planner's phi-theory model at the measured angle of attack,
  // f_a,z / m = (phi31 cos(alpha) + phi33 sin(alpha)) V^2, alpha of the air velocity.
  double phi_model_cz(const Eigen::Quaterniond& attitude,
                      const Eigen::Vector3d& air_velocity_ned) const {
    const double alpha = aero_estimator::angle_of_attack_rad(attitude, air_velocity_ned, M_PI / 2);
    return flat_cfg_.phi.phi31 * std::cos(alpha) + flat_cfg_.phi.phi33 * std::sin(alpha);
  }

  void update_trajectory() {
    msg::Trajectory m{};
    if (!trajectory_sub_.update(&m)) return;
    if (!mission_.take(m)) {
      ++rejected_trajectories_;
      return;
    }
    // Hover heading of the reference map: the direction the trajectory departs in.
    mission_.departure_heading_rad(&flat_cfg_.hover_heading_rad);
  }

  // Reference of stage k at time t_us + k dt.
  void set_references(uint64_t t_us, const mpc::MpcState& ms) {
    const double dt = mpc_.stage_dt_s();
    if (mission_.active(status_)) {
      const double t0 = mission_.mission_time_s(status_, t_us);
      for (int k = 0; k <= mpc_.num_stages(); ++k) {
        const mpc::StageReference r =
            mpc::sample_stage_reference(mission_.trajectory(), t0 + k * dt, flat_cfg_, wind_ned_);
        const Eigen::Vector3d yb = r.yb_valid ? r.yb : hold_yb_;
        mpc_.set_reference(k, r.position_m, r.velocity_mps, yb);
        if (k == 0) {
          ref_p_ = r.position_m;
          ref_v_ = r.velocity_mps;
          ref_a_ = r.acceleration_mps2;
          ref_yb_ = yb;
          ref_alpha_ = r.alpha_rad;
          ref_t_ = t0;
        }
      }
      hold_yb_ = horizontal_unit(ref_yb_, hold_yb_);
      return;
    }
    const Eigen::Vector3d p_hold = trajectory_msg::hold_point_m(status_, ms.position_m);
    for (int k = 0; k <= mpc_.num_stages(); ++k)
      mpc_.set_reference(k, p_hold, Eigen::Vector3d::Zero(), hold_yb_);
    ref_p_ = p_hold;
    ref_v_.setZero();
    ref_a_.setZero();
    ref_yb_ = hold_yb_;
    ref_alpha_ = M_PI / 2;
    ref_t_ = -1.0;
  }

  void publish_command(uint64_t now, uint64_t sample_us, mpc::MpcStatus st,
                       const mpc::MpcOutput& out) {
    msg::MpcCommand c = trajectory_msg::ControllerTopics::command(
        now, sample_us, mpc::usable(st), out.body_rate_radps, out.thrust_accel_mps2);
    const bool ok = c.valid;
    for (int i = 0; i < 4; ++i) c.motor_thrust_n[i] = ok ? out.motor_thrust_n[i] : 0.0;
    const auto q_next = out.predicted_state[1].segment<4>(mpc::sidx::kQuat);
    const bool q_ok = ok && q_next.allFinite();
    for (int i = 0; i < 4; ++i) c.q_predicted[i] = q_ok ? q_next[i] : (i == 0 ? 1.0 : 0.0);
    if (!ok) ++failures_;
    topics_.publish(c);
  }

  void publish_status(uint64_t now, uint8_t status, const mpc::MpcOutput* out) {
    msg::MpcStatus m{};
    m.timestamp = now;
    m.status = status;
    if (out != nullptr) {
      m.qp_status = static_cast<uint8_t>(out->qp_status);
      m.qp_iterations = static_cast<uint16_t>(out->qp_iterations);
      m.c_z = out->predicted_state[0][mpc::sidx::kCz];
    }
    m.kappa_per_m_rad = mpc_.cz_alpha_gain();
    topics_.publish_status(m);
  }

  void publish_status(uint64_t now, mpc::MpcStatus st, const mpc::MpcOutput* out) {
    uint8_t s = msg::MpcStatus::STATUS_OK;
    if (st == mpc::MpcStatus::kQpMaxIterations) s = msg::MpcStatus::STATUS_QP_MAX_ITER;
    if (!mpc::usable(st)) s = msg::MpcStatus::STATUS_FAILED;
    publish_status(now, s, out);
  }

  void publish_reference(uint64_t now) {
    topics_.publish_reference(now, ref_t_, ref_p_, ref_v_, ref_a_, ref_yb_, ref_alpha_,
                              mission_.phase_at(ref_t_));
  }

  mpc::TailsitterMpc mpc_;
  flatness::FlatnessConfig flat_cfg_;
  trajectory_msg::MissionTrajectory mission_;
  bool cz_from_phi_model_ = false;
  aero_estimator::LowSpeedDisturbance disturbance_;  // MPC_DIST_*: hover / hold in wind
  uint64_t period_us_ = 20000;
  uint64_t prepared_for_us_ = 0;
  uint32_t standby_div_ = 1, standby_cycles_ = 0;
  uint64_t solves_ = 0, failures_ = 0, rejected_trajectories_ = 0;
  uint32_t injected_fail_cycles_ = 0, injected_slow_cycles_ = 0;
  uint64_t overruns_ = 0;
  Eigen::Vector3d hold_yb_ = Eigen::Vector3d::UnitY();
  Eigen::Vector3d ref_p_ = Eigen::Vector3d::Zero(), ref_v_ = Eigen::Vector3d::Zero(),
                  ref_a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref_yb_ = Eigen::Vector3d::UnitY();
  double ref_alpha_ = 0.0, ref_t_ = -1.0;
  msg::CommanderStatus status_{};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Subscription<msg::AeroEstimate> aero_sub_{0};
  bus::Subscription<msg::WindEstimate> wind_sub_{0};
  Eigen::Vector3d wind_ned_ = Eigen::Vector3d::Zero();  // the model's, this cycle
  bool kappa_from_slope_ = false;
  bool kappa_curve_on_ = false;
  mpc::KappaCurve kappa_curve_{};
  bus::Subscription<msg::CzSlopeCurve> curve_sub_{0};
  aero_estimator::KappaSchedule kappa_schedule_;
  bus::Subscription<msg::MotorThrust> motors_sub_{0};
  bus::Subscription<msg::RateSetpoint> setpoint_sub_{0};
  bus::Subscription<msg::Trajectory> trajectory_sub_{0};
  bus::Subscription<msg::VehicleCommand> command_sub_{0};
  trajectory_msg::ControllerTopics topics_;
};

}  // namespace apflight::mpc_module

APFLIGHT_MODULE(mpc, apflight::mpc_module::MpcModule)
