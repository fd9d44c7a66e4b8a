# SPDX-License-Identifier: BSD-3-Clause
module_name: mpc
parameters:
  MPC_RATE_HZ:
    type: float
    default: 50.0
    min: 10.0
    max: 200.0
    unit: Hz
    description: Rate of the MPC work item.
  MPC_SBY_DIV:
    type: int32
    default: 2
    min: 1
    max: 10
    description:
      short: "Standby: the MPC solves every MPC_SBY_DIV-th cycle while another controller flies."
      long: "In take-off and landing a fresh command is still ready when the commander hands over (the hand-over restarts from the allocator's thrusts). MPC_SBY_DIV / MPC_RATE_HZ must stay below COM_MPC_TOUT; 1 solves every cycle."
  MPC_HORIZON:
    type: float
    default: 1.0
    min: 0.2
    max: 3.0
    unit: s
    description: Prediction horizon.
  MPC_STAGES:
    type: int32
    default: 20
    min: 5
    max: 40
    description: Number of shooting stages N over the horizon.
  MPC_SHIFT:
    type: int32
    default: 0
    min: 0
    max: 2
    description: Stages the previous solution is shifted by between cycles (0 when the MPC period is shorter than a stage).
  MPC_KAPPA:
    type: float
    default: -0.1
    min: -2.0
    max: 2.0
    unit: 1/(m rad)
    description:
      short: "Gain kappa of the c_z model dc_z/dt = kappa * alpha_dot."
      long: "With MPC_KAPPA_EST on, only the fallback while no slope is learnt around the current alpha (hover, the first transition). Values closer to 0 let the pitch loop oscillate (docs/control_design.md)."
  MPC_KAPPA_EST:
    type: bool
    default: true
    description: "kappa from the local slope dc_z/dalpha of the c_z(alpha) curve learnt in flight (estimator, aero_estimate.cz_alpha_slope_per_m_rad), scaled by MPC_KAPPA_SCL and clamped to [MPC_KAPPA_LO, MPC_KAPPA_HI]. false: the constant MPC_KAPPA (the paper's model)."
  MPC_KAPPA_CRV:
    type: bool
    default: false
    description:
      short: "kappa of each horizon stage from the learnt curve at the stage's predicted alpha."
      long: "With MPC_KAPPA_EST on: every stage of the horizon is linearised with the learnt slope (cz_slope_curve, scaled and clamped as MPC_KAPPA_EST) at the alpha the previous solution predicts there, instead of the slope at the current alpha for the whole horizon. Off: on lyu_global it lowers the 14 m/s circles' MaxAE and raises the 16 m/s / 40 m one's (docs/control_design.md, section Angle-of-attack limit cycle at high airspeed)."
  MPC_KAPPA_SCL:
    type: float
    default: 1.0
    min: 0.1
    max: 10.0
    description:
      short: "Factor on the learnt slope (1 = the slope itself)."
  MPC_KAPPA_LO:
    type: float
    default: -0.3
    min: -2.0
    max: 0.0
    unit: 1/(m rad)
    description: Most negative kappa taken from the learnt slope.
  MPC_KAPPA_HI:
    type: float
    default: -0.03
    min: -2.0
    max: 0.0
    unit: 1/(m rad)
    description:
      short: "Least negative kappa taken from the learnt slope."
      long: "Keeps kappa away from 0 on a post-stall plateau, where the learnt slope is about 0 and alpha would no longer change the modelled force (the vehicle then flies with a large sideslip)."
  MPC_QP_XY:
    type: float
    default: 15.0
    min: 0.0
    max: 1000.0
    unit: 1/m^2
    description: Position weight, north and east (Table I).
  MPC_QP_Z:
    type: float
    default: 80.0
    min: 0.0
    max: 1000.0
    unit: 1/m^2
    description:
      short: "Position weight, down."
      long: "Higher than the paper's Table I value (10) so that lifting airframes hold their height through the backward transition."
  MPC_QV:
    type: float
    default: 1.0
    min: 0.0
    max: 1000.0
    unit: s^2/m^2
    description: Velocity weight, all axes (Table I).
  MPC_QYB_XY:
    type: float
    default: 52.5
    min: 0.0
    max: 10000.0
    description: Lateral-axis (coordinated flight) weight, north and east components (Table I).
  MPC_QYB_Z:
    type: float
    default: 126.0
    min: 0.0
    max: 10000.0
    description: Lateral-axis weight, down component (Table I).
  MPC_R:
    type: float
    default: 0.03
    min: 0.00001
    max: 100.0
    unit: s^6/m^2
    description: Weight of the mass-normalised thrust rate u/m (Table I).
  MPC_U_MAX:
    type: float
    default: 5.0
    min: 0.1
    max: 100.0
    unit: m/s^3
    description: Bound of the mass-normalised thrust rate |u/m| (Table I).
  MPC_OMX_MAX:
    type: float
    default: 1.5
    min: 0.1
    max: 10.0
    unit: rad/s
    description: Body-rate bound about x_b (Table I).
  MPC_OMY_MAX:
    type: float
    default: 3.5
    min: 0.1
    max: 10.0
    unit: rad/s
    description:
      short: "Body-rate bound about y_b."
      long: "Higher than the paper's Table I value (2.5 rad/s) so that the backward transition pitches up in time at 14 m/s."
  MPC_OMZ_MAX:
    type: float
    default: 1.5
    min: 0.1
    max: 10.0
    unit: rad/s
    description: Body-rate bound about z_b (Table I).
  MPC_QP_ITER:
    type: int32
    default: 30
    min: 3
    max: 200
    description: Iteration cap of the interior-point QP solver.
  MPC_QP_WS_MU:
    type: float
    default: 0.01
    min: 0.0
    max: 1.0
    description: Dual warm start of the QP from the previous cycle's multipliers, each complementarity product lifted to at least this (0 = cold start every cycle).
  MPC_DIST_GAIN:
    type: float
    default: 1.0
    min: 0.0
    max: 1.0
    description: Share of the low-speed disturbance estimate (specific force the model does not explain, e.g. a steady wind's force in hover) given to the prediction model (0 = off, the paper's model).
  MPC_DIST_TAU:
    type: float
    default: 0.5
    min: 0.05
    max: 10.0
    unit: s
    description: Time constant of the low-pass on that disturbance.
  MPC_DIST_V1:
    type: float
    default: 3.0
    min: 0.0
    max: 20.0
    unit: m/s
    description: Ground speed up to which the disturbance estimate is used in full.
  MPC_DIST_V2:
    type: float
    default: 6.0
    min: 0.0
    max: 30.0
    unit: m/s
    description: Ground speed from which it is not used (linear fade from MPC_DIST_V1).
  MPC_DIST_MAX:
    type: float
    default: 4.0
    min: 0.0
    max: 20.0
    unit: m/s^2
    description: Bound on the magnitude of the disturbance acceleration.
  MPC_PHI33:
    type: float
    default: -0.0941
    min: -1.0
    max: 0.0
    unit: 1/m
    description: Flat-plate coefficient of the reference flatness map (must match the planner's).
  AER_CUTOFF_HZ:
    type: float
    default: 10.0
    min: 0.5
    max: 100.0
    unit: Hz
    description: Butterworth cut-off of the accelerometer filter of the c_z estimate.
  AER_LAG_COMP:
    type: bool
    default: false
    description:
      short: "Carry the MPC's initial c_z over the low-pass's lag along the learnt c_z(alpha) curve."
      long: "c_z is low-passed (AER_CUTOFF_HZ) and lags alpha; the curve learns from alpha through the same filter, so c_z at the present alpha is c_z + C(alpha) - C(alpha filtered) (aero_estimate.c_z_now). Off: it removes lyu_global's level-flight alpha limit cycle at 16 m/s but raises the backward transition's MaxAE (docs/control_design.md, section Angle-of-attack limit cycle at high airspeed)."
  AER_V0:
    type: float
    default: 1.0
    min: 0.1
    max: 10.0
    unit: m/s
    description: Denominator offset of the c_z estimate, c_z = f_z / (V^2 + v0^2).
