// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// SITL plant of the quadrotor tail-sitter: rigid body + four first-order motors + aerodynamics +
// ground contact, integrated by SUNDIALS CVODE (Adams, fixed-point iteration).
//
// Use: construct (allocates everything), reset(), then per physics step set_motor_throttle(),
// set_wind_ned(), step(dt). step() is allocation-free and exception-free; the throttles are held
// constant over each step (the wind ramps, see set_wind_ned) and CVODE stops exactly at the
// step boundary.
//
// Ground: plane z = 0 (NED). Touchdown is located by CVODE root finding (no penetration), is
// perfectly inelastic (no bounce) with Coulomb friction; while resting, the ground reaction
// cancels any downward acceleration, static friction holds the vehicle (and the accelerometer
// reads -g) while the horizontal force is within mu N, kinetic friction stops a sliding vehicle
// between steps, and the ground holds the attitude (body rates decay). Lift-off happens once net
// force points up.
//
// Aerodynamics: the airframe model's wrench, made continuous on the span axis where alpha is
// undefined (continuous_aero.hpp, PlantParams::aero_span_cone_half_angle_rad), plus roll and yaw
// rate damping (PlantParams::aero_rate_damping), which the static airframe data lack.
//
// Physics rate: the accuracy depends on the step (CVODE's history is kept across the step
// boundaries, see IntegratorParams). Against an RK4 reference over a 3 s manoeuvre with 400 Hz
// commands and wind: 2 kHz (0.5 ms) 3e-5 m, 800 Hz (1.25 ms) 1e-4 m, 400 Hz 6e-4 m. 800 Hz keeps
// the 400 Hz IMU integral (every 2nd step) at about 1.8 us of CPU per simulated millisecond.
#include <array>
#include <cstdint>
#include <memory>

#include "aero/aero_model.hpp"
#include "plant/plant_dynamics.hpp"
#include "plant/plant_params.hpp"
#include "plant/plant_state.hpp"

namespace apflight::sitl {

// Integrator counters since construction (for profiling and tests).
struct PlantStats {
  long steps = 0;             // step() calls that succeeded
  long internal_steps = 0;    // CVODE internal steps
  long rhs_evaluations = 0;   // CVODE right-hand side evaluations
  long reinits = 0;           // CVodeReInit calls
  long renormalizations = 0;  // quaternion renormalisations
  long touchdowns = 0;
  long recoveries = 0;  // steps retried after a CVODE failure (see step())
  long recovered = 0;   // of which the retry succeeded
};

class Plant {
 public:
  // aero may be null (no aerodynamics); it must outlive the plant. Invalid params leave the plant
  // unusable: ok() is false, error() says why, and step() returns false.
  Plant(const PlantParams& params, const aero::AeroModel* aero);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  bool ok() const { return ok_; }
  // Last error (construction, bad input, CVODE failure); empty string if none.
  const char* error() const { return error_; }

  // Sets the state (quaternion normalised, non-finite parts replaced by the defaults of
  // PlantState, a position below the ground lifted onto it). Returns false if something was
  // replaced. Clears the inputs (throttle 0, no wind, efficiency 1) and the touchdown record.
  bool reset(const PlantState& initial);

  // Throttles in [0, 1] (clamped; NaN -> 0), held from the next step on.
  void set_motor_throttle(const std::array<double, kNumMotors>& throttle_0_1);
  // Wind in NED, m/s (non-finite -> zero wind, returns false). Over the next step the wind
  // ramps linearly from its current value to this one (a first-order hold: a turbulence model
  // updated every step stays continuous, which keeps CVODE's history valid). A change larger
  // than IntegratorParams::wind_step_restart_threshold_mps is a gust step instead: applied at
  // once, with a CVODE restart.
  bool set_wind_ned(const Eigen::Vector3d& wind_ned_mps);
  // Thrust efficiency per motor for fault injection, clamped to [0, 1]; non-finite -> rejected.
  bool set_motor_efficiency(const std::array<double, kNumMotors>& efficiency_0_1);

  // Advances by dt_s (0 < dt_s <= 1 s). A CVODE failure is retried once from the step's start
  // (history dropped, small first step). Returns false on bad dt or if that fails too: the
  // state is then left as it was before the call (finite) and error() describes the failure.
  bool step(double dt_s);

  const PlantState& state() const { return state_; }
  bool ground_contact() const { return ground_contact_; }
  // Outputs at the current state (evaluated on demand once per step).
  const PlantOutputs& outputs();
  const PlantStats& stats() const { return stats_; }
  const PlantParams& params() const { return dynamics_.params(); }

 private:
  struct Cvode;  // SUNDIALS handles, kept out of this header
  friend struct PlantCallbacks;

  int rhs(double t, const double* x, double* x_dot);
  // Motor thrusts at time t within the current step: the exact first-order response to the
  // held target, tau f' = target - f, from the thrusts at the step start.
  Eigen::Vector4d thrust_at(double t) const;
  double ground_root(const double* x) const;
  void record_cvode_error(const char* function, const char* msg);
  bool fail(const char* message);
  bool reinit(double t);
  // CVODE from time_s_ to t_end, handling touchdowns: nullptr, or why it failed (and
  // cvode_failed_ says whether CVode itself gave up).
  const char* integrate(double t_end);
  bool at_ground_level() const;
  // Contact from the net force with these thrusts and wind at the current state.
  void decide_contact(const Eigen::Vector4d& thrust_n, const Eigen::Vector3d& wind_ned_mps);
  // The wind at time t within the current step (the first-order hold of set_wind_ned).
  Eigen::Vector3d wind_at(double t) const;
  void touchdown();
  void apply_friction(double max_speed_change_mps);
  void end_of_step_constraints(double dt_s);
  void store_state();
  double ground_z() const { return -dynamics_.params().ground.contact_height_m; }
  void update_thrust_targets();

  TailsitterDynamics dynamics_;
  bool ok_ = false;
  char error_[256] = {};

  std::unique_ptr<Cvode> cvode_;
  double* x_ = nullptr;  // packed state, the data of CVODE's N_Vector
  std::array<double, state_index::kSize> x_saved_{};

  HeldInputs inputs_;
  Eigen::Vector4d thrust_n_ = Eigen::Vector4d::Zero();         // at time_s_
  Eigen::Vector4d thrust_start_n_ = Eigen::Vector4d::Zero();   // at thrust_t0_s_
  Eigen::Vector4d thrust_target_n_ = Eigen::Vector4d::Zero();  // held over the step
  double thrust_t0_s_ = 0.0;
  double step_dt_s_ = 1.0;
  Eigen::Vector3d wind_start_ned_mps_ = Eigen::Vector3d::Zero();  // at the step start
  bool wind_jump_ = false;
  double inv_motor_tau_ = 1.0;
  std::array<double, kNumMotors> throttle_{};
  std::array<double, kNumMotors> efficiency_{1.0, 1.0, 1.0, 1.0};
  double normal_accel_mps2_ = 0.0;  // ground reaction per unit mass at the step start
  bool ground_contact_ = false;
  bool ground_stick_ = false;  // resting, held by static friction (see HeldInputs)
  // Horizontal speed below which a resting vehicle can stick (friction zeroes the residue).
  static constexpr double kStickSpeedMps = 1e-6;
  // The touchdown root fires this far below the ground plane (touchdown() then puts the vehicle
  // on it): a vehicle lifting off from exactly the plane starts at the root, where the
  // integrator's rounding noise alone (1e-20 m) made "touchdowns" nanoseconds apart.
  static constexpr double kTouchdownDepthM = 1e-9;
  bool needs_reinit_ = true;
  bool cvode_failed_ = false;

  double time_s_ = 0.0;
  PlantState state_;
  PlantOutputs outputs_;
  bool outputs_valid_ = false;
  PlantStats stats_;
};

}  // namespace apflight::sitl
