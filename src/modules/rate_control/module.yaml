# SPDX-License-Identifier: BSD-3-Clause
module_name: rate_control
parameters:
  RC_KP:
    type: float
    default: 80.0
    min: 1.0
    max: 500.0
    unit: 1/s
    description:
      short: "Body-rate proportional gain (angular acceleration per rate error), all axes."
      long: "Lower gains let the MPC and the rate loop oscillate in pitch (a limit cycle near 45, a crash at 25); higher gains raise the overshoot of a 0.5 rad/s rate step (14 % at 80, 21 % at 100)."
  RC_KI:
    type: float
    default: 100.0
    min: 0.0
    max: 2000.0
    unit: 1/s^2
    description: Body-rate integral gain, all axes.
  RC_KD:
    type: float
    default: 1.8
    min: 0.0
    max: 20.0
    description: Body-rate derivative gain (on the measurement), all axes.
  RC_THR_KP:
    type: float
    default: 0.5
    min: 0.0
    max: 5.0
    description: Thrust-axis specific-force proportional gain.
  RC_THR_KI:
    type: float
    default: 6.0
    min: 0.0
    max: 100.0
    unit: 1/s
    description: Thrust-axis specific-force integral gain (rejects the axial aerodynamic force c_x).
  RC_HOV_DAMP:
    type: float
    default: 1.2
    min: 0.0
    max: 5.0
    unit: 1/s
    description: Hover controller (take-off, landing, fallback) horizontal speed-loop gain (0 = pure nose-up).
  RC_HOV_POS:
    type: float
    default: 0.8
    min: 0.0
    max: 5.0
    unit: 1/s
    description: Hover controller horizontal position gain (speed setpoint per metre of error from the latched hold point; 0 = no position hold).
  RC_HOV_VI:
    type: float
    default: 0.4
    min: 0.0
    max: 5.0
    unit: 1/s^2
    description: Hover controller horizontal speed integral gain; learns the steady force of a wind (0 = off).
  RC_HOV_VMAX:
    type: float
    default: 1.5
    min: 0.1
    max: 5.0
    unit: m/s
    description: Hover controller largest horizontal speed used to return to the hold point.
  RC_HOV_GND_H:
    type: float
    default: 1.0
    min: 0.0
    max: 10.0
    unit: m
    description: Landing height above the take-off point below which the hover controller stops holding position (speed damping and the learnt wind force only).
  RC_HOV_TILT:
    type: float
    default: 0.35
    min: 0.05
    max: 1.1
    unit: rad
    description: Hover controller largest tilt of the thrust axis from vertical.
  RC_I_LIM:
    type: float
    default: 150.0
    min: 0.0
    max: 2000.0
    unit: rad/s^2
    description: Body-rate integrator limit, as angular acceleration (150 rad/s^2 ~ 2.7 N m about y_b); must cover the airframe's aerodynamic moments, which the stack does not model.
  RC_ACC_MAX:
    type: float
    default: 400.0
    min: 10.0
    max: 5000.0
    unit: rad/s^2
    description: Clamp of the angular acceleration demand of the rate loop.
  RC_DOB_HZ:
    type: float
    default: 10.0
    min: 0.0
    max: 100.0
    unit: Hz
    description:
      short: "Cutoff of the external-moment observer of the rate loop; 0 turns it off."
      long: "The observer (J dOmega/dt + Omega x J Omega - lagged motor moment, low-passed) is subtracted from the moment demand and held at zero within RC_HOV_GND_H of the ground in take-off and landing. It cancels the airframe's aerodynamic pitch stiffness, so it needs the MPC's kappa to fit the airframe (MPC_KAPPA_EST on): with a constant kappa the angle of attack swings widely in level flight (docs/control_design.md)."
  RC_DOB_LIM:
    type: float
    default: 3.0
    min: 0.0
    max: 20.0
    unit: N m
    description: Clamp of the external-moment estimate per axis.
