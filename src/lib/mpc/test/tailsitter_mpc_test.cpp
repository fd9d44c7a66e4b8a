// SPDX-License-Identifier: BSD-3-Clause
#include "mpc/tailsitter_mpc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>

#include "constants/constants.hpp"
#include "mpc/quaternion_chart.hpp"
#include "mpc/test/transition_scenario.hpp"
#include "qp/ocp_qp_io.hpp"

namespace apflight::mpc {
namespace {

constexpr double kFlatPlateCz = -0.0941;  // planner's flat-plate phi_33 (aero README), 1/m

void expect_output_finite(const MpcOutput& out) {
  EXPECT_TRUE(out.body_rate_radps.allFinite());
  EXPECT_TRUE(std::isfinite(out.thrust_accel_mps2));
  EXPECT_TRUE(out.motor_thrust_n.allFinite());
  EXPECT_TRUE(out.thrust_rate_nps.allFinite());
  for (const auto& s : out.predicted_state) EXPECT_TRUE(s.allFinite());
  for (const auto& u : out.predicted_input) EXPECT_TRUE(u.allFinite());
}

struct LoopStats {
  double max_pos_err = 0, final_pos_err = 0, final_vel_err = 0, final_yb_err = 0;
  double max_rate_violation = -1, max_thrust_violation = -1, max_rate_input = 0;
  int not_ok = 0, steps = 0, steps_at_input_bound = 0, steps_at_rate_bound = 0;
};

// Closed loop: the MPC commands u_0 for one stage; the plant integrates it with 10 RK4 steps.
// reference(t, &p, &v) gives the position / velocity reference (y_b,ref = east). cz_of_alpha
// (optional: NaN = keep) overrides the plant's c_z before every plant step (a plant whose
// normal force follows the angle of attack; the MPC then gets c_z as its estimate).
template <typename RefFn, typename CzFn>
LoopStats run_loop(const MpcParams& params, const MpcModelParams& plant_params, RefFn reference,
                   double duration_s, StateVec x, CzFn cz_of_alpha) {
  auto mpc = std::make_unique<TailsitterMpc>(params);
  EXPECT_TRUE(mpc->params_valid());
  const TailsitterModel plant(plant_params);
  EXPECT_EQ(mpc->initialize(scenario::measure(x), x.segment<4>(sidx::kThrust)), MpcStatus::kOk);
  const double dt = mpc->stage_dt_s();
  const int steps = static_cast<int>(std::round(duration_s / dt));
  const double u_max = params.limits.thrust_rate_max_mps3 * plant_params.mass_kg;
  LoopStats st;
  MpcOutput out;
  for (int i = 0; i < steps; ++i) {
    const double t = i * dt;
    for (int k = 0; k <= mpc->num_stages(); ++k) {
      Eigen::Vector3d p, v;
      reference(t + k * dt, &p, &v);
      mpc->set_reference(k, p, v, Eigen::Vector3d::UnitY());
    }
    const MpcStatus status = mpc->feedback(scenario::measure(x), &out);
    if (status != MpcStatus::kOk) ++st.not_ok;
    EXPECT_TRUE(usable(status)) << "t=" << t << " " << to_string(status);
    const int sub = 10;
    for (int j = 0; j < sub; ++j) {
      const double cz = cz_of_alpha(x);
      if (std::isfinite(cz)) x(sidx::kCz) = cz;
      x = plant.step(x, out.thrust_rate_nps, dt / sub, 1);
    }
    Eigen::Vector3d p_ref, v_ref;
    reference(t + dt, &p_ref, &v_ref);
    const Eigen::Vector3d yb = attitude(x) * Eigen::Vector3d::UnitY();
    st.max_pos_err = std::max(st.max_pos_err, (x.segment<3>(sidx::kPos) - p_ref).norm());
    st.final_pos_err = (x.segment<3>(sidx::kPos) - p_ref).norm();
    st.final_vel_err = (x.segment<3>(sidx::kVel) - v_ref).norm();
    st.final_yb_err = (yb - Eigen::Vector3d::UnitY()).norm();
    const Eigen::Vector3d rate_margin =
        x.segment<3>(sidx::kRate).cwiseAbs() - params.limits.body_rate_max_radps;
    st.max_rate_violation = std::max(st.max_rate_violation, rate_margin.maxCoeff());
    st.steps_at_rate_bound += rate_margin.maxCoeff() > -0.02 ? 1 : 0;
    const Eigen::Vector4d fc = x.segment<4>(sidx::kThrust);
    st.max_thrust_violation =
        std::max({st.max_thrust_violation, params.limits.motor_thrust_min_n - fc.minCoeff(),
                  fc.maxCoeff() - params.limits.motor_thrust_max_n});
    const double u_abs = out.thrust_rate_nps.cwiseAbs().maxCoeff();
    st.max_rate_input = std::max(st.max_rate_input, u_abs / plant_params.mass_kg);
    st.steps_at_input_bound += u_abs > u_max - 1e-3 ? 1 : 0;
    ++st.steps;
  }
  return st;
}

template <typename CzFn>
LoopStats run_transition(const MpcParams& params, const MpcModelParams& plant_params,
                         const scenario::Acceleration& sc, double duration_s, double cz0,
                         CzFn cz_of_alpha) {
  return run_loop(
      params, plant_params,
      [&sc](double t, Eigen::Vector3d* p, Eigen::Vector3d* v) { sc.sample(t, p, v); }, duration_s,
      scenario::hover_state(plant_params, sc.altitude_m, cz0), cz_of_alpha);
}

TEST(TailsitterMpc, ClosedLoopTransitionOnItsOwnModel) {
  MpcParams params;
  params.model.cz_alpha_gain_per_m_rad = 0.0;  // c_z stays the flat-plate value: a consistent plant
  const scenario::Acceleration sc;             // hover -> 8 m/s north in 6 s
  const LoopStats st = run_transition(params, params.model, sc, 12.0, kFlatPlateCz,
                                      [](const StateVec&) { return std::nan(""); });
  EXPECT_LT(st.max_pos_err, 0.5);
  EXPECT_LT(st.final_pos_err, 0.05);
  EXPECT_LT(st.final_vel_err, 0.05);
  EXPECT_LT(st.final_yb_err, 0.01);
  EXPECT_LT(st.max_rate_violation, 0.02);    // soft bound: small violations allowed
  EXPECT_LT(st.max_thrust_violation, 0.05);  // soft bound
  EXPECT_LE(st.max_rate_input, params.limits.thrust_rate_max_mps3 * (1.0 + 1e-6));  // hard
  EXPECT_EQ(st.not_ok, 0);
  std::cout << "max |p err| " << st.max_pos_err << " m, final |p err| " << st.final_pos_err
            << " m, final |v err| " << st.final_vel_err << " m/s\n";
}

// Plant with c_z = phi_33 sin(alpha) (flat plate), MPC with the default kappa and c_z measured.
TEST(TailsitterMpc, ClosedLoopTransitionWithAngleDependentCz) {
  const MpcParams params;
  MpcModelParams plant_params = params.model;
  plant_params.cz_alpha_gain_per_m_rad = 0.0;
  const scenario::Acceleration sc;
  auto cz_of_alpha = [](const StateVec& x) {
    const Eigen::Vector3d vb = attitude(x).conjugate() * x.segment<3>(sidx::kVel);
    if (vb.norm() < 0.5) return kFlatPlateCz;  // alpha = 90 deg in hover
    return kFlatPlateCz * std::sin(std::atan2(vb.z(), vb.x()));
  };
  const LoopStats st = run_transition(params, plant_params, sc, 12.0, kFlatPlateCz, cz_of_alpha);
  EXPECT_LT(st.max_pos_err, 0.8);
  EXPECT_LT(st.final_pos_err, 0.1);
  EXPECT_LT(st.final_vel_err, 0.1);
  EXPECT_LT(st.final_yb_err, 0.01);
  EXPECT_LT(st.max_rate_violation, 0.02);
  EXPECT_LT(st.max_thrust_violation, 0.05);
  EXPECT_LE(st.max_rate_input, params.limits.thrust_rate_max_mps3 * (1.0 + 1e-6));
  std::cout << "max |p err| " << st.max_pos_err << " m, final |p err| " << st.final_pos_err
            << " m, final |v err| " << st.final_vel_err << " m/s\n";
}

// A 6 m sideways step of the hover reference: the MPC saturates the thrust rates and the body
// rates, and must respect those bounds (input hard, rate soft) while converging to the new point.
TEST(TailsitterMpc, ClosedLoopRepositionWithActiveBounds) {
  MpcParams params;
  params.model.cz_alpha_gain_per_m_rad = 0.0;
  const Eigen::Vector3d target(0.0, 6.0, -20.0);
  const LoopStats st = run_loop(
      params, params.model,
      [&target](double, Eigen::Vector3d* p, Eigen::Vector3d* v) {
        *p = target;
        v->setZero();
      },
      10.0, scenario::hover_state(params.model, 20.0, kFlatPlateCz),
      [](const StateVec&) { return std::nan(""); });
  EXPECT_GT(st.steps_at_input_bound, 3);  // the bounds are really active
  EXPECT_GT(st.steps_at_rate_bound, 3);
  EXPECT_LE(st.max_rate_input, params.limits.thrust_rate_max_mps3 * (1.0 + 1e-9));
  EXPECT_LT(st.max_rate_violation, 0.05);
  EXPECT_LT(st.max_thrust_violation, 0.05);
  EXPECT_LT(st.final_pos_err, 0.05);
  EXPECT_LT(st.final_vel_err, 0.05);
  EXPECT_LT(st.final_yb_err, 0.01);
  std::cout << "steps at input bound " << st.steps_at_input_bound << ", at rate bound "
            << st.steps_at_rate_bound << ", max rate violation " << st.max_rate_violation
            << " rad/s\n";
}

// Nonlinear cost of an input sequence, by rollout: independent of the QP assembly.
double rollout_cost(const TailsitterModel& m, const MpcParams& params, const StateVec& x0,
                    const std::array<InputVec, kMaxStages>& u, const Eigen::Vector3d& p_ref,
                    const Eigen::Vector3d& v_ref) {
  const MpcWeights& w = params.weights;
  const double dt = params.horizon_s / params.num_stages;
  const double r_u = w.thrust_rate / (params.model.mass_kg * params.model.mass_kg);
  StateVec x = x0;
  double cost = 0.0;
  for (int k = 0; k < params.num_stages; ++k) {
    cost += 0.5 * r_u * u[k].squaredNorm();
    x = m.step(x, u[k], dt, params.rk4_substeps);
    const Eigen::Vector3d ep = x.segment<3>(sidx::kPos) - p_ref;
    const Eigen::Vector3d ev = x.segment<3>(sidx::kVel) - v_ref;
    const Eigen::Vector3d ey = attitude(x) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY();
    cost += 0.5 * (ep.dot(w.position.cwiseProduct(ep)) + ev.dot(w.velocity.cwiseProduct(ev)) +
                   ey.dot(w.lateral_axis.cwiseProduct(ey)));
  }
  return cost;
}

// With the state frozen and no shift, repeated RTI steps are a full SQP: they must converge to a
// dynamically consistent trajectory that is a local minimum of the nonlinear problem.
TEST(TailsitterMpc, SqpConvergesToLocalMinimumOfNonlinearProblem) {
  MpcParams params;
  params.shift_stages = 0;
  params.qp.tol_stationarity = params.qp.tol_equality = params.qp.tol_inequality =
      params.qp.tol_complementarity = 1e-10;
  auto mpc = std::make_unique<TailsitterMpc>(params);
  const TailsitterModel model(params.model);
  StateVec x0 = scenario::hover_state(params.model, 20.0, kFlatPlateCz);
  // a small hover offset, tilt and rates (so that no bound is active at the optimum)
  x0.segment<3>(sidx::kPos) += Eigen::Vector3d(0.03, 0.04, -0.02);
  const Eigen::Quaterniond q =
      scenario::hover_attitude() * quat_exp(Eigen::Vector3d(0.02, -0.01, 0.03));
  x0.segment<4>(sidx::kQuat) = quat_to_vec(q);
  x0.segment<3>(sidx::kRate) = Eigen::Vector3d(0.05, -0.05, 0.02);
  const Eigen::Vector3d p_ref(0.0, 0.0, -20.0), v_ref = Eigen::Vector3d::Zero();
  for (int k = 0; k <= mpc->num_stages(); ++k) {
    ASSERT_EQ(mpc->set_reference(k, p_ref, v_ref, Eigen::Vector3d::UnitY()), MpcStatus::kOk);
  }
  ASSERT_EQ(mpc->initialize(scenario::measure(x0), x0.segment<4>(sidx::kThrust)), MpcStatus::kOk);
  MpcOutput out;
  double last_step = 0.0;
  for (int it = 0; it < 30; ++it) {
    std::array<StateVec, kMaxStages + 1> before;
    for (int k = 0; k <= mpc->num_stages(); ++k) before[k] = mpc->predicted_state(k);
    ASSERT_EQ(mpc->feedback(scenario::measure(x0), &out), MpcStatus::kOk) << "iteration " << it;
    last_step = 0.0;
    for (int k = 0; k <= mpc->num_stages(); ++k) {
      last_step = std::max(last_step, boxminus(mpc->predicted_state(k), before[k]).norm());
    }
  }
  EXPECT_LT(last_step, 1e-8);
  // dynamically consistent (gaps closed) and on the unit sphere
  for (int k = 0; k < mpc->num_stages(); ++k) {
    const StateVec next = model.step(mpc->predicted_state(k), mpc->predicted_input(k),
                                     mpc->stage_dt_s(), params.rk4_substeps);
    EXPECT_LT(boxminus(next, mpc->predicted_state(k + 1)).norm(), 1e-8) << "stage " << k;
    EXPECT_NEAR(mpc->predicted_state(k).segment<4>(sidx::kQuat).norm(), 1.0, 1e-14);
  }
  // bounds inactive here, so first-order optimality = zero gradient of the rollout cost
  std::array<InputVec, kMaxStages> u_opt{};
  for (int k = 0; k < mpc->num_stages(); ++k) u_opt[k] = mpc->predicted_input(k);
  const double j_opt = rollout_cost(model, params, x0, u_opt, p_ref, v_ref);
  double u_max = 0.0, rate_max = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < mpc->num_stages(); ++k) {
    u_max = std::max(u_max, u_opt[k].cwiseAbs().maxCoeff());
    rate_max = std::max(rate_max, (mpc->predicted_state(k + 1).segment<3>(sidx::kRate).cwiseAbs() -
                                   params.limits.body_rate_max_radps)
                                      .maxCoeff());
  }
  ASSERT_LT(u_max, 0.9 * params.limits.thrust_rate_max_mps3 * params.model.mass_kg);
  ASSERT_LT(rate_max, -0.5);
  std::mt19937 rng(1);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 5; ++trial) {
    std::array<InputVec, kMaxStages> d{};
    for (int k = 0; k < mpc->num_stages(); ++k) d[k] = InputVec(nd(rng), nd(rng), nd(rng), nd(rng));
    const double eps = 1e-3;
    auto perturbed = [&](double s) {
      std::array<InputVec, kMaxStages> u = u_opt;
      for (int k = 0; k < mpc->num_stages(); ++k) u[k] += s * d[k];
      return rollout_cost(model, params, x0, u, p_ref, v_ref);
    };
    const double jp = perturbed(eps), jm = perturbed(-eps);
    EXPECT_LT(std::abs(jp - jm) / (2 * eps), 1e-5) << "directional derivative not zero";
    EXPECT_GT(jp, j_opt);
    EXPECT_GT(jm, j_opt);
    EXPECT_GT(perturbed(0.5), j_opt);  // and a larger step is worse too
  }
}

MpcState nominal_hover_state() {
  return scenario::measure(scenario::hover_state(MpcModelParams{}, 20.0, kFlatPlateCz));
}

void set_hover_references(TailsitterMpc* mpc) {
  for (int k = 0; k <= mpc->num_stages(); ++k) {
    mpc->set_reference(k, Eigen::Vector3d(0, 0, -20), Eigen::Vector3d::Zero(),
                       Eigen::Vector3d::UnitY());
  }
}

TEST(TailsitterMpc, NanStateGivesFailureStatusAndFiniteOutput) {
  auto mpc = std::make_unique<TailsitterMpc>(MpcParams{});
  set_hover_references(mpc.get());
  MpcOutput out;
  // before any valid state: hover-hold fallback, finite
  MpcState bad = nominal_hover_state();
  bad.velocity_mps.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mpc->feedback(bad, &out), MpcStatus::kInvalidState);
  expect_output_finite(out);
  EXPECT_EQ(out.status, MpcStatus::kInvalidState);
  // a good step, then NaN in each field in turn: failure status, finite output = previous plan
  ASSERT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kOk);
  const Eigen::Vector4d good_thrust = out.motor_thrust_n;
  for (int field = 0; field < 5; ++field) {
    MpcState s = nominal_hover_state();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (field == 0) s.position_m.x() = nan;
    if (field == 1) s.velocity_mps.z() = std::numeric_limits<double>::infinity();
    if (field == 2) s.attitude.w() = nan;
    if (field == 3) s.body_rate_radps.y() = nan;
    if (field == 4) s.cz_per_m = nan;
    EXPECT_EQ(mpc->feedback(s, &out), MpcStatus::kInvalidState) << "field " << field;
    expect_output_finite(out);
    EXPECT_LT((out.motor_thrust_n - good_thrust).norm(), 1.0);
  }
  MpcState zero_q = nominal_hover_state();
  zero_q.attitude.coeffs().setZero();
  EXPECT_EQ(mpc->feedback(zero_q, &out), MpcStatus::kInvalidState);
  // and it recovers on the next valid state
  EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kOk);
  expect_output_finite(out);
}

TEST(TailsitterMpc, InvalidReferenceIsRejected) {
  auto mpc = std::make_unique<TailsitterMpc>(MpcParams{});
  MpcOutput out;
  // no reference at all
  EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kInvalidReference);
  expect_output_finite(out);
  set_hover_references(mpc.get());
  EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mpc->set_reference(3, Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::UnitY()),
            MpcStatus::kInvalidReference);
  EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kInvalidReference);
  expect_output_finite(out);
  EXPECT_EQ(mpc->set_reference(3, Eigen::Vector3d(0, 0, -20), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d(0, 0.1, 0)),
            MpcStatus::kInvalidReference);  // |y_b,ref| far from 1
  EXPECT_EQ(mpc->set_reference(99, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::UnitY()),
            MpcStatus::kInvalidReference);
  set_hover_references(mpc.get());
  EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kOk);
}

TEST(TailsitterMpc, InvalidParamsAreRejectedSafely) {
  for (int which = 0; which < 5; ++which) {
    MpcParams p;
    if (which == 0) p.num_stages = kMaxStages + 1;
    if (which == 1) p.horizon_s = -1.0;
    if (which == 2) p.model.mass_kg = std::nan("");
    if (which == 3) p.limits.motor_thrust_max_n = p.limits.motor_thrust_min_n;
    if (which == 4) p.weights.thrust_rate = 0.0;
    auto mpc = std::make_unique<TailsitterMpc>(p);
    EXPECT_FALSE(mpc->params_valid());
    set_hover_references(mpc.get());
    MpcOutput out;
    EXPECT_EQ(mpc->prepare(), MpcStatus::kInvalidParams);
    EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kInvalidParams);
    expect_output_finite(out);
  }
}

// configure() on a solver that has flown gives the same solver as constructing one: the same
// outputs, bit for bit, over a few real-time iterations from an offset state.
TEST(TailsitterMpc, ConfigureAfterUseActsAsFreshConstruction) {
  MpcParams first;
  first.num_stages = 12;
  first.horizon_s = 0.6;
  MpcParams second;
  second.weights.thrust_rate *= 2.0;
  auto used = std::make_unique<TailsitterMpc>(first);
  set_hover_references(used.get());
  MpcState s = nominal_hover_state();
  s.position_m.x() += 1.0;
  MpcOutput out_used, out_fresh;
  ASSERT_TRUE(usable(used->feedback(s, &out_used)));
  used->set_wind(Eigen::Vector3d(3.0, 0.0, 0.0));
  used->set_external_acceleration(Eigen::Vector3d(0.0, 0.5, 0.0));

  EXPECT_TRUE(used->configure(second));
  EXPECT_FALSE(used->initialized());
  auto fresh = std::make_unique<TailsitterMpc>(second);
  EXPECT_EQ(used->num_stages(), fresh->num_stages());
  // The references went with the old parameters: no solve until new ones are set.
  EXPECT_EQ(used->feedback(s, &out_used), MpcStatus::kInvalidReference);
  EXPECT_EQ(fresh->feedback(s, &out_fresh), MpcStatus::kInvalidReference);
  for (int step = 0; step < 4; ++step) {
    set_hover_references(used.get());
    set_hover_references(fresh.get());
    const MpcStatus st_used = used->feedback(s, &out_used);
    ASSERT_EQ(st_used, fresh->feedback(s, &out_fresh)) << "step " << step;
    ASSERT_TRUE(usable(st_used));
    EXPECT_EQ(out_used.body_rate_radps, out_fresh.body_rate_radps) << "step " << step;
    EXPECT_EQ(out_used.thrust_accel_mps2, out_fresh.thrust_accel_mps2) << "step " << step;
    EXPECT_EQ(out_used.motor_thrust_n, out_fresh.motor_thrust_n) << "step " << step;
    EXPECT_EQ(out_used.qp_iterations, out_fresh.qp_iterations) << "step " << step;
    EXPECT_EQ(used->prepare(), fresh->prepare());
    s.position_m.x() -= 0.2;
  }

  MpcParams invalid = second;
  invalid.horizon_s = -1.0;
  EXPECT_FALSE(used->configure(invalid));
  EXPECT_FALSE(used->params_valid());
  EXPECT_EQ(used->feedback(s, &out_used), MpcStatus::kInvalidParams);
  expect_output_finite(out_used);
}

TEST(TailsitterMpc, QpIterationLimitIsUsable) {
  MpcParams p;
  p.qp.max_iterations = 2;
  auto mpc = std::make_unique<TailsitterMpc>(p);
  set_hover_references(mpc.get());
  MpcState s = nominal_hover_state();
  s.position_m.x() += 3.0;  // far enough that 2 IPM iterations do not converge
  MpcOutput out;
  const MpcStatus st = mpc->feedback(s, &out);
  EXPECT_EQ(st, MpcStatus::kQpMaxIterations);
  EXPECT_TRUE(usable(st));
  EXPECT_EQ(out.qp_iterations, 2);
  expect_output_finite(out);
}

TEST(TailsitterMpc, PrepareBeforeInitializationAndHorizonParameters) {
  MpcParams p;
  p.num_stages = 30;
  p.horizon_s = 1.5;
  auto mpc = std::make_unique<TailsitterMpc>(p);
  EXPECT_EQ(mpc->prepare(), MpcStatus::kNotInitialized);
  EXPECT_EQ(mpc->num_stages(), 30);
  EXPECT_DOUBLE_EQ(mpc->stage_dt_s(), 0.05);
  set_hover_references(mpc.get());
  MpcOutput out;
  EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kOk);
  EXPECT_EQ(out.num_stages, 30);
  // at the hover trim with a hover reference nothing moves
  EXPECT_LT(out.body_rate_radps.norm(), 1e-6);
  EXPECT_NEAR(out.thrust_accel_mps2, kGravity_mps2, 1e-6);
  EXPECT_EQ(mpc->prepare(), MpcStatus::kOk);
  EXPECT_EQ(mpc->feedback(nominal_hover_state(), &out), MpcStatus::kOk);
}

TEST(TailsitterMpc, RecordedQpRoundTrips) {
  auto mpc = std::make_unique<TailsitterMpc>(MpcParams{});
  set_hover_references(mpc.get());
  MpcState s = nominal_hover_state();
  s.velocity_mps.x() = 1.0;
  MpcOutput out;
  ASSERT_EQ(mpc->feedback(s, &out), MpcStatus::kOk);
  std::stringstream ss;
  mpc->write_last_qp(ss);
  auto qp = std::make_unique<TailsitterMpc::Qp>();
  std::string error;
  ASSERT_TRUE(qp::read_ocp_qp(ss, *qp, static_cast<TailsitterMpc::QpSolution*>(nullptr), &error))
      << error;
  EXPECT_EQ(qp->N, mpc->num_stages());
  for (int k = 0; k < qp->N; ++k) {
    EXPECT_EQ(qp->A[k], mpc->last_qp().A[k]);
    EXPECT_EQ(qp->ubu[k], mpc->last_qp().ubu[k]);
  }
}

}  // namespace
}  // namespace apflight::mpc

namespace apflight::mpc {
namespace {

// Each stage of the horizon is linearised with the kappa curve at the alpha the previous
// solution predicts for it (air-relative); stage 0, which starts at the measured state, with the
// caller's kappa; without a curve every stage with the caller's kappa.
TEST(TailsitterMpc, StagesTakeKappaFromTheCurveAtTheirPredictedAlpha) {
  const MpcParams params;
  auto mpc = std::make_unique<TailsitterMpc>(params);
  ASSERT_TRUE(mpc->params_valid());
  const double pitch = 20.0 * M_PI / 180.0;  // level flight north at 12 m/s, alpha = pitch
  StateVec x;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
  x << 0.0, 0.0, -20.0, 12.0, 0.0, 0.0, q.w(), q.x(), q.y(), q.z(), 0.0, 0.3, 0.0, -0.07,
      Eigen::Vector4d::Constant(1.0);
  ASSERT_EQ(mpc->initialize(scenario::measure(x), x.segment<4>(sidx::kThrust)), MpcStatus::kOk);
  for (int k = 0; k <= mpc->num_stages(); ++k) {
    const double t = k * mpc->stage_dt_s();
    mpc->set_reference(k, Eigen::Vector3d(12.0 * t, 0.0, -20.0), Eigen::Vector3d(12.0, 0.0, 0.0),
                       Eigen::Vector3d::UnitY());
  }
  KappaCurve curve;  // kappa = -0.3 + 0.2 alpha [rad] over -30 .. 120 deg
  curve.alpha_min_rad = -30.0 * M_PI / 180.0;
  curve.step_rad = 2.5 * M_PI / 180.0;
  curve.num_points = 60;
  for (int i = 0; i < 60; ++i) {
    curve.kappa_per_m_rad[i] = -0.3 + 0.2 * (curve.alpha_min_rad + (i + 0.5) * curve.step_rad);
    curve.valid[i] = true;
  }
  const double scalar = -0.1;
  mpc->set_cz_alpha_gain(scalar);
  mpc->set_kappa_curve(curve);
  ASSERT_EQ(mpc->prepare(), MpcStatus::kOk);
  EXPECT_EQ(mpc->stage_kappa(0), scalar);
  double spread = 0.0;
  for (int k = 1; k < mpc->num_stages(); ++k) {
    const StateVec& s = mpc->predicted_state(k);
    const Eigen::Vector3d vb = attitude(s).conjugate() * s.segment<3>(sidx::kVel);
    const double alpha = std::atan2(vb.z(), vb.x());
    EXPECT_NEAR(mpc->stage_kappa(k), -0.3 + 0.2 * alpha, 1e-9) << "stage " << k;
    spread = std::max(spread, std::abs(mpc->stage_kappa(k) - mpc->stage_kappa(1)));
  }
  EXPECT_GT(spread, 1e-3);  // the pitching rollout moves alpha along the horizon
  mpc->set_kappa_curve(KappaCurve{});
  ASSERT_EQ(mpc->prepare(), MpcStatus::kOk);
  for (int k = 0; k < mpc->num_stages(); ++k) EXPECT_EQ(mpc->stage_kappa(k), scalar);
}

}  // namespace
}  // namespace apflight::mpc
