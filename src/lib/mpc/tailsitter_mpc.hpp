// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Aerodynamic-prior-free MPC of the tail-sitter (paper Sec. IV-B), solved by SQP real-time
// iterations (one Gauss-Newton QP per control step) on the prediction model of
// tailsitter_model.hpp.
//
// OCP, stages k = 0..N, dt = horizon / N:
//   min  1/2 sum_k ( |p_k - p_ref,k|^2_Qp + |v_k - v_ref,k|^2_Qv + |y_b,k - y_b,ref,k|^2_Qyb )
//      + 1/2 sum_{k<N} |u_k / m|^2_R  + slack penalties
//   s.t. s_{k+1} = step(s_k, u_k)                      (RK4, tailsitter_model.hpp)
//        s_0 = measured state, with f_c,0 taken from the previous solution (paper Sec. IV-C)
//        -Omega_max <= Omega_B,k <= Omega_max,  f_min <= f_c,k <= f_max   (k >= 1, soft: L1 + L2)
//        |u_k / m| <= u_max                            (hard)
// y_b = R e_y is the body y axis in world coordinates, compared component-wise with the
// reference (the caller samples the planned trajectory through the flatness map). The cost is
// the paper's integral divided by dt (same minimiser); the state term of stage 0 is constant and
// dropped. R weights the mass-normalised thrust rate u/m [m/s^3] because Table I gives the
// matching bound mass-normalised (5 m/s^3); in newtons R / m^2 applies to u.
//
// Real-time iteration (Gros et al., "From linear to nonlinear MPC: bridging the gap via the
// real-time iteration"): prepare() shifts the previous solution by shift_stages, linearises the
// dynamics along it (exact RK4 sensitivities in the attitude error chart) and builds the QP;
// feedback() embeds the measured state as the QP's initial value, solves the QP once with the
// Riccati interior-point solver and applies the full step. The QP is in deltas around the
// shifted solution, so the shifted solution is the QP's natural warm start (the zero step).
//
// Flight-path safe: fixed-size storage, no heap after construction, no exceptions, no I/O
// (except write_last_qp, a recording hook for set-up / logging threads). The object is large
// (~1 MB: QP data and solver workspace): construct it once, off the task stack.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <ostream>

#include "mpc/kappa_curve.hpp"
#include "mpc/tailsitter_model.hpp"
#include "qp/ocp_qp.hpp"
#include "qp/riccati_ipm.hpp"

namespace apflight::mpc {

inline constexpr int kMaxStages = 40;

// Table I of the paper.
struct MpcWeights {
  Eigen::Vector3d position = Eigen::Vector3d(15.0, 15.0, 10.0);       // Q_p [1/m^2]
  Eigen::Vector3d velocity = Eigen::Vector3d(1.0, 1.0, 1.0);          // Q_v [s^2/m^2]
  Eigen::Vector3d lateral_axis = Eigen::Vector3d(52.5, 52.5, 126.0);  // Q_yb (world x, y, z) [-]
  double thrust_rate = 0.03;  // R on u / m [s^6/m^2], the same for each motor
  // Penalties of the soft state bounds per unit of violation (rad/s or N), in the units of the
  // cost above: linear (exact-penalty part) and quadratic.
  double slack_linear = 100.0;
  double slack_quadratic = 100.0;
};

struct MpcLimits {
  Eigen::Vector3d body_rate_max_radps = Eigen::Vector3d(1.5, 2.5, 1.5);  // Table I
  double motor_thrust_min_n = 0.0;
  double motor_thrust_max_n = 12.0;
  double thrust_rate_max_mps3 = 5.0;  // |u_i / m|, Table I (mass-normalised)
};

struct MpcParams {
  MpcModelParams model;
  MpcWeights weights;
  MpcLimits limits;
  double horizon_s = 1.0;
  int num_stages = 20;   // N, 1..kMaxStages
  int rk4_substeps = 1;  // RK4 steps per stage (1..16)
  // Stages the previous solution is shifted by in prepare(): 1 when the MPC runs once per stage
  // (20 Hz with the defaults), 0 when it runs much faster than the stage rate.
  int shift_stages = 1;
  // Time between feedback() calls. With shift_stages = 0 (the MPC runs faster than its stage
  // rate), the unmeasured thrusts f_c,0 are advanced along the previous solution by this much
  // at every feedback (f_c,0 <- f_c,0 + u_0 * period), so they follow the thrust the MPC
  // commanded instead of freezing at their first value. 0: not advanced.
  double control_period_s = 0.0;
  // QP solver settings. Tolerances 1e-6 (solver default 1e-8): one QP per control step is solved
  // around an inexact linearisation point, so more accuracy buys nothing (saves ~1 iteration).
  // Dual warm start from the previous cycle (the active set changes little between cycles).
  qp::IpmSettings qp = default_qp_settings();

  static qp::IpmSettings default_qp_settings() {
    qp::IpmSettings s;
    s.tol_stationarity = s.tol_equality = s.tol_inequality = s.tol_complementarity = 1e-6;
    s.warm_start_dual_mu = 1e-2;  // 7 -> 4 iterations per cycle along a transition
    return s;
  }
};

bool valid(const MpcParams& p);

enum class MpcStatus : uint8_t {
  kOk = 0,
  kQpMaxIterations = 1,   // QP stopped at its iteration or time limit; the iterate is used
  kQpFailed = 2,          // QP infeasible / numerical failure; previous solution kept
  kNonFinite = 3,         // linearisation or update produced NaN/inf; previous solution kept
  kInvalidState = 4,      // measured state not finite (or zero quaternion)
  kInvalidReference = 5,  // a reference stage missing or not finite, |y_b,ref| not ~1
  kInvalidParams = 6,     // MpcParams rejected at construction
  kNotInitialized = 7,    // prepare() before any state was given
};

const char* to_string(MpcStatus s);
// The commands of an MpcOutput with this status come from a fresh solution.
inline bool usable(MpcStatus s) {
  return s == MpcStatus::kOk || s == MpcStatus::kQpMaxIterations;
}

// The estimated part of the augmented state (EKF + aero_estimator); f_c comes from the MPC itself.
struct MpcState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();          // NED
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();        // NED
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> world
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();
  double cz_per_m = 0.0;
};

struct MpcOutput {
  MpcOutput() {
    for (auto& s : predicted_state) s.setZero();
    for (auto& u : predicted_input) u.setZero();
  }
  MpcStatus status = MpcStatus::kNotInitialized;
  // Commands for the low-level loop: predicted values at the next stage (t + dt), as the paper.
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();
  double thrust_accel_mps2 = 0.0;                             // a_T = sum(f_c) / m
  Eigen::Vector4d motor_thrust_n = Eigen::Vector4d::Zero();   // f_c at the next stage
  Eigen::Vector4d thrust_rate_nps = Eigen::Vector4d::Zero();  // u_0
  // Predicted trajectory (stages 0..num_stages; zero beyond), for logging.
  int num_stages = 0;
  double stage_dt_s = 0.0;
  std::array<StateVec, kMaxStages + 1> predicted_state{};
  std::array<InputVec, kMaxStages> predicted_input{};
  // QP diagnostics of this step.
  qp::QpStatus qp_status = qp::QpStatus::kInvalidInput;
  int qp_iterations = 0;
  double qp_solve_time_us = 0.0;
};

class TailsitterMpc {
 public:
  using Qp = qp::OcpQp<kNe, kNu, kMaxStages>;
  using QpSolution = qp::OcpQpSolution<kNe, kNu, kMaxStages>;

  explicit TailsitterMpc(const MpcParams& params) : model_(params.model) { configure(params); }

  // Takes new parameters and drops the solution, the references and the warm start: the solver
  // is then as if constructed with `params`. Returns params_valid(). Not for the control loop's
  // hot path (it rewrites the whole QP), but allocation-free.
  bool configure(const MpcParams& params);

  bool params_valid() const { return params_ok_; }
  const MpcParams& params() const { return params_; }
  int num_stages() const { return n_; }
  double stage_dt_s() const { return dt_; }

  // Reference of stage k = 0..N at time t_now + k dt (stage 0 is not penalised and may be left
  // unset). Set the references of the coming step before prepare(); prepare() copies them into
  // the QP.
  // y_b,ref is normalised; it must have a norm in [0.5, 2].
  MpcStatus set_reference(int k, const Eigen::Vector3d& p_ref_m, const Eigen::Vector3d& v_ref_mps,
                          const Eigen::Vector3d& yb_ref);

  // Sets the initial guess: the rollout of the model from `state` with the given motor thrusts
  // and zero thrust rates. feedback() does this itself on its first call, with the hover split
  // m g / 4 per motor, if initialize() was not called.
  MpcStatus initialize(const MpcState& state, const Eigen::Vector4d& motor_thrust_n);
  void reset() {
    solver_.clear_dual_warm_start();
    initialized_ = false;
    prepared_ = false;
  }
  bool initialized() const { return initialized_; }

  // The model's external acceleration d (tailsitter_model.hpp), used from the next prepare().
  void set_external_acceleration(const Eigen::Vector3d& accel_ned_mps2) {
    model_.set_external_acceleration(accel_ned_mps2);
  }
  // The model's wind (tailsitter_model.hpp), used from the next prepare().
  void set_wind(const Eigen::Vector3d& wind_ned_mps) { model_.set_wind(wind_ned_mps); }
  // The model's kappa (tailsitter_model.hpp), used from the next prepare(): for every stage
  // without a kappa curve, or where the curve has nothing at the stage's alpha.
  void set_cz_alpha_gain(double kappa_per_m_rad) {
    if (std::isfinite(kappa_per_m_rad)) kappa_per_m_rad_ = kappa_per_m_rad;
  }
  double cz_alpha_gain() const { return kappa_per_m_rad_; }
  // kappa as a function of alpha (kappa_curve.hpp), used from the next prepare(): stage k is
  // linearised with the curve at its predicted air-relative alpha. num_points = 0: off.
  void set_kappa_curve(const KappaCurve& c) { kappa_curve_ = c; }
  // The kappa stage k was last linearised with.
  double stage_kappa(int k) const { return stage_kappa_[static_cast<std::size_t>(k)]; }

  // Preparation phase: shift (if a feedback happened since the last prepare), linearise, build
  // the QP. Call between control steps; feedback() calls it itself if it was not called.
  MpcStatus prepare();

  // Feedback phase: solve the QP for the measured state and update the solution. out is always
  // written and always finite: on a failure status it holds the previous solution's prediction
  // (or hover-hold values if there is none) and the status says it is not fresh.
  MpcStatus feedback(const MpcState& measured, MpcOutput* out);

  // The current solution (the linearisation point of the next prepare, before its shift).
  const StateVec& predicted_state(int k) const { return x_[k]; }
  const InputVec& predicted_input(int k) const { return u_[k]; }

  // The QP of the last feedback (with its solution), in the format of qp/ocp_qp_io.hpp.
  // Allocates and does I/O: not for the flight path.
  void write_last_qp(std::ostream& os) const;
  const Qp& last_qp() const { return qp_; }

 private:
  void shift();
  void build_costs_and_bounds();
  double kappa_of_stage(const StateVec& x) const;
  StateVec to_augmented(const MpcState& m, const Eigen::Vector4d& motor_thrust_n) const;
  void fill_output(MpcStatus status, MpcOutput* out) const;

  MpcParams params_;
  bool params_ok_ = false;
  TailsitterModel model_;
  double kappa_per_m_rad_ = 0.0;
  KappaCurve kappa_curve_{};
  std::array<double, kMaxStages> stage_kappa_{};
  int n_ = 0;
  double dt_ = 0.0;
  double input_weight_ = 0.0;  // R / m^2 on u in N/s
  double thrust_rate_max_nps_ = 0.0;

  bool initialized_ = false;
  bool prepared_ = false;
  bool needs_shift_ = false;

  std::array<StateVec, kMaxStages + 1> x_{};
  std::array<InputVec, kMaxStages> u_{};
  std::array<Eigen::Vector3d, kMaxStages + 1> p_ref_{}, v_ref_{}, yb_ref_{};
  std::array<bool, kMaxStages + 1> ref_set_{};
  std::array<StateVec, kMaxStages + 1> x_candidate_{};  // the SQP update before it is committed
  std::array<InputVec, kMaxStages> u_candidate_{};

  Qp qp_{};
  QpSolution qp_sol_{};
  qp::RiccatiIpm<kNe, kNu, kMaxStages> solver_{};
  qp::QpStatus last_qp_status_ = qp::QpStatus::kInvalidInput;
  qp::IpmInfo last_qp_info_{};
};

}  // namespace apflight::mpc
