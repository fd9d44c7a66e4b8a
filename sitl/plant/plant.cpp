// SPDX-License-Identifier: BSD-3-Clause
#include "plant/plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "aero/air_angles.hpp"

namespace apflight::sitl {

namespace si = state_index;

struct Plant::Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNNonlinearSolver nls = nullptr;
  void* mem = nullptr;
  ~Cvode() {
    if (mem != nullptr) CVodeFree(&mem);
    if (nls != nullptr) SUNNonlinSolFree(nls);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

struct PlantCallbacks {
  static int rhs(realtype t, N_Vector y, N_Vector y_dot, void* self) {
    return static_cast<Plant*>(self)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(y_dot));
  }
  static int root(realtype /*t*/, N_Vector y, realtype* g, void* self) {
    g[0] = static_cast<Plant*>(self)->ground_root(N_VGetArrayPointer(y));
    return 0;
  }
  static void error(int code, const char* /*module*/, const char* function, char* msg, void* self) {
    if (code < 0) static_cast<Plant*>(self)->record_cvode_error(function, msg);
  }
};

Plant::Plant(const PlantParams& params, const aero::AeroModel* aero) : dynamics_(params, aero) {
  if (const char* why = plant_params_error(params)) {
    std::snprintf(error_, sizeof(error_), "invalid PlantParams: %s", why);
    return;
  }
  cvode_ = std::make_unique<Cvode>();
  Cvode& c = *cvode_;
  const IntegratorParams& ip = params.integrator;
  bool good = SUNContext_Create(nullptr, &c.ctx) == 0;
  if (good) c.y = N_VNew_Serial(si::kSize, c.ctx);
  good = good && c.y != nullptr;
  if (good) {
    x_ = N_VGetArrayPointer(c.y);
    std::fill(x_, x_ + si::kSize, 0.0);
    x_[si::kQuaternion] = 1.0;
    c.mem = CVodeCreate(CV_ADAMS, c.ctx);
  }
  good = good && c.mem != nullptr;
  good = good && CVodeSetErrHandlerFn(c.mem, &PlantCallbacks::error, this) == CV_SUCCESS;
  good = good && CVodeInit(c.mem, &PlantCallbacks::rhs, 0.0, c.y) == CV_SUCCESS;
  good = good && CVodeSetUserData(c.mem, this) == CV_SUCCESS;
  good =
      good && CVodeSStolerances(c.mem, ip.relative_tolerance, ip.absolute_tolerance) == CV_SUCCESS;
  if (good) c.nls = SUNNonlinSol_FixedPoint(c.y, 0, c.ctx);
  good = good && c.nls != nullptr;
  good = good && CVodeSetNonlinearSolver(c.mem, c.nls) == CV_SUCCESS;
  good = good && CVodeSetMaxNumSteps(c.mem, ip.max_internal_steps) == CV_SUCCESS;
  good = good && CVodeRootInit(c.mem, 1, &PlantCallbacks::root) == CV_SUCCESS;
  int descending = 1;  // only z increasing through the ground (moving down) is a touchdown
  good = good && CVodeSetRootDirection(c.mem, &descending) == CV_SUCCESS;
  good = good && CVodeSetNoInactiveRootWarn(c.mem) == CV_SUCCESS;
  if (!good) {
    if (error_[0] == '\0') std::snprintf(error_, sizeof(error_), "CVODE set-up failed");
    return;
  }
  inv_motor_tau_ = 1.0 / params.motor_time_constant_s;
  ok_ = true;
  reset(PlantState{});
}

Plant::~Plant() = default;

bool Plant::fail(const char* message) {
  std::snprintf(error_, sizeof(error_), "%s", message);
  return false;
}

void Plant::record_cvode_error(const char* function, const char* msg) {
  std::snprintf(error_, sizeof(error_), "CVODE %s: %s", function != nullptr ? function : "?",
                msg != nullptr ? msg : "");
}

Eigen::Vector3d Plant::wind_at(double t) const {
  const double ramp = std::clamp((t - thrust_t0_s_) / step_dt_s_, 0.0, 1.0);
  return wind_start_ned_mps_ + (inputs_.wind_ned_mps - wind_start_ned_mps_) * ramp;
}

int Plant::rhs(double t, const double* x, double* x_dot) {
  ++stats_.rhs_evaluations;
  HeldInputs u = inputs_;
  u.wind_ned_mps = wind_at(t);
  // 1: recoverable error, CVODE retries with a smaller step (and gives up eventually).
  return dynamics_.derivative(x, thrust_at(t), u, x_dot) ? 0 : 1;
}

Eigen::Vector4d Plant::thrust_at(double t) const {
  const double decay = std::exp(-(t - thrust_t0_s_) * inv_motor_tau_);
  return thrust_target_n_ + (thrust_start_n_ - thrust_target_n_) * decay;
}

double Plant::ground_root(const double* x) const {
  return ground_contact_ ? -1.0 : x[si::kPosition + 2] - ground_z() - kTouchdownDepthM;
}

bool Plant::reinit(double t) {
  needs_reinit_ = false;
  ++stats_.reinits;
  if (CVodeReInit(cvode_->mem, t, cvode_->y) != CV_SUCCESS) return false;
  return true;
}

bool Plant::reset(const PlantState& s) {
  bool clean = true;
  auto vec = [&clean](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    if (v.allFinite()) return v;
    clean = false;
    return Eigen::Vector3d::Zero();
  };
  time_s_ = std::isfinite(s.time_s) ? s.time_s : (clean = false, 0.0);
  Eigen::Vector3d p = vec(s.position_ned_m);
  const Eigen::Vector3d v = vec(s.velocity_ned_mps);
  const Eigen::Vector3d w = vec(s.body_rate_radps);
  Eigen::Quaterniond q = s.attitude_b_to_ned;
  const double qn = q.norm();
  if (!std::isfinite(qn) || qn < 1e-6) {
    q = PlantState{}.attitude_b_to_ned;
    clean = false;
  } else {
    q.coeffs() /= qn;
  }
  if (p.z() > ground_z()) {
    p.z() = ground_z();
    clean = false;
  }
  if (x_ == nullptr) return false;
  for (int i = 0; i < 3; ++i) {
    x_[si::kPosition + i] = p(i);
    x_[si::kVelocity + i] = v(i);
    x_[si::kBodyRate + i] = w(i);
  }
  x_[si::kQuaternion] = q.w();
  x_[si::kQuaternion + 1] = q.x();
  x_[si::kQuaternion + 2] = q.y();
  x_[si::kQuaternion + 3] = q.z();
  for (int i = 0; i < kNumMotors; ++i) {
    const double f = s.motor_thrust_n[static_cast<std::size_t>(i)];
    const bool good = std::isfinite(f) && f >= 0.0;
    clean = clean && good;
    thrust_n_(i) = good ? f : 0.0;
  }
  throttle_.fill(0.0);
  efficiency_.fill(1.0);
  inputs_ = HeldInputs{};
  wind_start_ned_mps_.setZero();
  wind_jump_ = false;
  update_thrust_targets();
  outputs_ = PlantOutputs{};
  ground_contact_ = false;
  ground_stick_ = false;
  decide_contact(thrust_n_, wind_start_ned_mps_);
  needs_reinit_ = true;
  store_state();
  return clean;
}

void Plant::update_thrust_targets() {
  for (std::size_t i = 0; i < throttle_.size(); ++i) {
    thrust_target_n_(static_cast<Eigen::Index>(i)) =
        efficiency_[i] * params().motor_curve.thrust_from_throttle(throttle_[i]);
  }
}

void Plant::set_motor_throttle(const std::array<double, kNumMotors>& throttle_0_1) {
  for (std::size_t i = 0; i < throttle_.size(); ++i) {
    const double t = throttle_0_1[i];
    throttle_[i] = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  }
  update_thrust_targets();
}

bool Plant::set_wind_ned(const Eigen::Vector3d& wind_ned_mps) {
  const bool good = wind_ned_mps.allFinite();
  const Eigen::Vector3d wind = good ? wind_ned_mps : Eigen::Vector3d::Zero();
  // inputs_.wind_ned_mps is the wind at the end of the last step, i.e. the current wind.
  const double change = (wind - wind_start_ned_mps_).norm();
  wind_jump_ = change > params().integrator.wind_step_restart_threshold_mps;
  inputs_.wind_ned_mps = wind;
  outputs_valid_ = false;
  return good;
}

bool Plant::set_motor_efficiency(const std::array<double, kNumMotors>& efficiency_0_1) {
  for (double e : efficiency_0_1) {
    if (!std::isfinite(e)) return false;
  }
  for (std::size_t i = 0; i < efficiency_.size(); ++i)
    efficiency_[i] = std::clamp(efficiency_0_1[i], 0.0, 1.0);
  update_thrust_targets();
  return true;
}

bool Plant::at_ground_level() const {
  return x_[si::kPosition + 2] >= ground_z() - params().ground.contact_tolerance_m;
}

void Plant::apply_friction(double max_speed_change_mps) {
  const double vn = x_[si::kVelocity];
  const double ve = x_[si::kVelocity + 1];
  const double speed = std::hypot(vn, ve);
  if (speed == 0.0) return;
  const double scale = speed <= max_speed_change_mps ? 0.0 : 1.0 - max_speed_change_mps / speed;
  x_[si::kVelocity] = vn * scale;
  x_[si::kVelocity + 1] = ve * scale;
  needs_reinit_ = true;
}

void Plant::touchdown() {
  const double vz = std::max(x_[si::kVelocity + 2], 0.0);
  const Eigen::Map<const Eigen::Vector3d> v(x_ + si::kVelocity);
  outputs_.touchdown_speed_mps = v.norm();
  outputs_.touchdown_vertical_speed_mps = vz;
  ++outputs_.touchdown_count;
  ++stats_.touchdowns;
  x_[si::kPosition + 2] = ground_z();
  x_[si::kVelocity + 2] = 0.0;                                // perfectly inelastic: no bounce
  apply_friction(params().ground.friction_coefficient * vz);  // Coulomb impulse of the impact
  needs_reinit_ = true;
}

void Plant::decide_contact(const Eigen::Vector4d& thrust_n, const Eigen::Vector3d& wind_ned_mps) {
  const bool was = ground_contact_;
  const bool stick_was = ground_stick_;
  ground_contact_ = false;
  normal_accel_mps2_ = 0.0;
  if (at_ground_level()) {
    if (x_[si::kVelocity + 2] > 0.0) touchdown();
    HeldInputs free_inputs = inputs_;
    free_inputs.ground_contact = false;
    free_inputs.wind_ned_mps = wind_ned_mps;
    std::array<double, si::kSize> x_dot{};
    DynamicsDetail detail;
    if (dynamics_.derivative(x_, thrust_n, free_inputs, x_dot.data(), &detail)) {
      const double az = detail.free_acceleration_ned_mps2.z();
      ground_contact_ = az >= 0.0;  // net force presses the vehicle onto the ground
      normal_accel_mps2_ = ground_contact_ ? az : 0.0;
      // Static friction: at rest (horizontally), it holds while the horizontal force is within
      // mu N. Otherwise the vehicle slides and kinetic friction acts between the steps.
      const double speed_h = std::hypot(x_[si::kVelocity], x_[si::kVelocity + 1]);
      ground_stick_ = ground_contact_ && speed_h <= kStickSpeedMps &&
                      detail.free_acceleration_ned_mps2.head<2>().norm() <=
                          params().ground.friction_coefficient * az;
      if (ground_stick_ && speed_h > 0.0) {
        x_[si::kVelocity] = 0.0;
        x_[si::kVelocity + 1] = 0.0;
        needs_reinit_ = true;
      }
    }
  }
  if (!ground_contact_) ground_stick_ = false;
  inputs_.ground_contact = ground_contact_;
  if (was != ground_contact_ || stick_was != ground_stick_) needs_reinit_ = true;
  inputs_.ground_stick = ground_stick_;
}

void Plant::end_of_step_constraints(double dt_s) {
  if (ground_contact_) {
    apply_friction(params().ground.friction_coefficient * normal_accel_mps2_ * dt_s);
  }
  if (x_[si::kPosition + 2] > ground_z()) {  // numerical residue only: touchdowns are roots
    x_[si::kPosition + 2] = ground_z();
    x_[si::kVelocity + 2] = std::min(x_[si::kVelocity + 2], 0.0);
    needs_reinit_ = true;
  }
  double* q = x_ + si::kQuaternion;
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(qn - 1.0) > params().integrator.quaternion_renormalization_threshold) {
    for (int i = 0; i < 4; ++i) q[i] /= qn;
    ++stats_.renormalizations;
    needs_reinit_ = true;
  }
}

void Plant::store_state() {
  state_.time_s = time_s_;
  state_.position_ned_m = Eigen::Map<const Eigen::Vector3d>(x_ + si::kPosition);
  state_.velocity_ned_mps = Eigen::Map<const Eigen::Vector3d>(x_ + si::kVelocity);
  state_.attitude_b_to_ned = Eigen::Quaterniond(x_[si::kQuaternion], x_[si::kQuaternion + 1],
                                                x_[si::kQuaternion + 2], x_[si::kQuaternion + 3])
                                 .normalized();
  state_.body_rate_radps = Eigen::Map<const Eigen::Vector3d>(x_ + si::kBodyRate);
  for (int i = 0; i < kNumMotors; ++i)
    state_.motor_thrust_n[static_cast<std::size_t>(i)] = thrust_n_(i);
  outputs_valid_ = false;
}

const char* Plant::integrate(double t_end) {
  void* mem = cvode_->mem;
  cvode_failed_ = false;
  if (CVodeSetStopTime(mem, t_end) != CV_SUCCESS) return "CVodeSetStopTime failed";
  for (int events = 0;; ++events) {
    long nst_before = 0;
    long nst_after = 0;
    CVodeGetNumSteps(mem, &nst_before);
    realtype t_reached = time_s_;
    const int flag = CVode(mem, t_end, cvode_->y, &t_reached, CV_NORMAL);
    CVodeGetNumSteps(mem, &nst_after);
    stats_.internal_steps += nst_after - nst_before;
    if (flag == CV_ROOT_RETURN && events < 8) {
      touchdown();
      // The net force at the touchdown instant: the thrust and wind have moved on since the
      // step start (with the step-start thrust, a vehicle whose motors spin down through the
      // weight lifted off again at once, touchdown after touchdown).
      decide_contact(thrust_at(t_reached), wind_at(t_reached));
      if (!reinit(t_reached)) return "CVodeReInit failed";
      if (CVodeSetStopTime(mem, t_end) != CV_SUCCESS) return "CVodeSetStopTime failed";
      continue;
    }
    if (flag < 0) {
      cvode_failed_ = true;
      return "CVode failed";
    }
    if (flag == CV_ROOT_RETURN ||
        std::abs(t_reached - t_end) > 1e-9 * std::max(1.0, std::abs(t_end))) {
      return "CVode stopped before the end of the step";
    }
    return nullptr;
  }
}

bool Plant::step(double dt_s) {
  if (!ok_) return false;
  if (!(dt_s > 0.0 && dt_s <= 1.0)) return fail("step: dt_s must be in (0, 1] s");
  error_[0] = '\0';
  std::copy(x_, x_ + si::kSize, x_saved_.begin());
  const bool contact_saved = ground_contact_;
  const bool stick_saved = ground_stick_;
  const double normal_saved = normal_accel_mps2_;
  const PlantOutputs outputs_saved = outputs_;
  const Eigen::Vector4d thrust_saved = thrust_n_;
  auto restore_saved = [&]() {
    std::copy(x_saved_.begin(), x_saved_.end(), x_);
    ground_contact_ = contact_saved;
    normal_accel_mps2_ = normal_saved;
    inputs_.ground_contact = contact_saved;
    ground_stick_ = stick_saved;
    inputs_.ground_stick = stick_saved;
    outputs_ = outputs_saved;
    thrust_n_ = thrust_saved;
  };
  auto restore = [&](const char* why) {
    restore_saved();
    reinit(time_s_);
    if (error_[0] == '\0') fail(why);
    store_state();
    return false;
  };

  const double t_end = time_s_ + dt_s;
  thrust_start_n_ = thrust_n_;
  thrust_t0_s_ = time_s_;
  step_dt_s_ = dt_s;
  if (wind_jump_) {  // gust step: applied at once
    wind_start_ned_mps_ = inputs_.wind_ned_mps;
    needs_reinit_ = true;
    wind_jump_ = false;
  }
  decide_contact(thrust_n_, wind_start_ned_mps_);
  if (needs_reinit_ || params().integrator.reinit_every_step) {
    if (!reinit(time_s_)) return restore("CVodeReInit failed");
  }
  const char* why = integrate(t_end);
  if (why != nullptr && cvode_failed_) {
    // The solver itself gave up (error test, mxstep, a transient right-hand-side error): one
    // more attempt over the same step from the saved state, with the multistep history dropped
    // and a small first step. The physics is unchanged, so a success is as valid as a first-try
    // one; a second failure ends the step as before.
    ++stats_.recoveries;
    restore_saved();
    error_[0] = '\0';
    if (!reinit(time_s_)) return restore("CVodeReInit failed");
    CVodeSetInitStep(cvode_->mem, dt_s * params().integrator.retry_initial_step_fraction);
    why = integrate(t_end);
    CVodeSetInitStep(cvode_->mem, 0.0);  // back to CVODE's own estimate at the next restart
    if (why == nullptr) ++stats_.recovered;
  }
  if (why != nullptr) return restore(why);
  end_of_step_constraints(dt_s);
  for (int i = 0; i < si::kSize; ++i) {
    if (!std::isfinite(x_[i])) return restore("non-finite state after the step");
  }
  time_s_ = t_end;
  thrust_n_ = thrust_at(t_end);
  wind_start_ned_mps_ = inputs_.wind_ned_mps;
  store_state();
  ++stats_.steps;
  return true;
}

const PlantOutputs& Plant::outputs() {
  if (outputs_valid_ || x_ == nullptr) return outputs_;
  outputs_valid_ = true;
  outputs_.time_s = time_s_;
  outputs_.body_rate_radps = state_.body_rate_radps;
  outputs_.motor_thrust_n = state_.motor_thrust_n;
  outputs_.ground_contact = ground_contact_;
  std::array<double, si::kSize> x_dot{};
  DynamicsDetail d;
  if (dynamics_.derivative(x_, thrust_n_, inputs_, x_dot.data(), &d)) {
    outputs_.specific_force_b_mps2 = d.specific_force_b_mps2;
    outputs_.acceleration_ned_mps2 = d.acceleration_ned_mps2;
    outputs_.air_velocity_b_mps = d.air_velocity_b_mps;
    outputs_.aero_wrench = d.aero_wrench;
    outputs_.air = aero::air_angles(d.air_velocity_b_mps);
  }
  return outputs_;
}

}  // namespace apflight::sitl
