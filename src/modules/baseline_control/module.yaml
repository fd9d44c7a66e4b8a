# SPDX-License-Identifier: BSD-3-Clause
module_name: baseline_control
parameters:
  CTL_CONTROLLER:
    type: int32
    default: 0
    min: 0
    max: 4
    description: Trajectory controller publishing mpc_command. 0 = ap-mpc (c_z estimated online); 1 = phi-mpc (the same MPC, c_z from the phi-theory model); 2 = hf-mpc (error-state MPC on the airframe model file); 3 = cascaded-pid (flatness-based, alpha from the airframe model file); 4 = linear-transition (pitch ramps with altitude hold in missions, cascaded-pid otherwise).
  BC_KP_XY:
    type: float
    default: 5.0
    min: 0.0
    max: 50.0
    unit: 1/s^2
    description: cascaded-pid horizontal position gain.
  BC_KP_Z:
    type: float
    default: 6.0
    min: 0.0
    max: 50.0
    unit: 1/s^2
    description: cascaded-pid vertical position gain.
  BC_KD_XY:
    type: float
    default: 3.0
    min: 0.0
    max: 50.0
    unit: 1/s
    description: cascaded-pid horizontal velocity gain.
  BC_KD_Z:
    type: float
    default: 4.0
    min: 0.0
    max: 50.0
    unit: 1/s
    description: cascaded-pid vertical velocity gain.
  BC_KI:
    type: float
    default: 0.5
    min: 0.0
    max: 20.0
    unit: 1/s^3
    description: cascaded-pid position integral gain (all axes).
  BC_K_ATT:
    type: float
    default: 6.0
    min: 0.1
    max: 50.0
    unit: 1/s
    description: cascaded-pid attitude gain about y_b and z_b.
  BC_K_ATT_X:
    type: float
    default: 2.0
    min: 0.1
    max: 50.0
    unit: 1/s
    description: cascaded-pid attitude gain about the thrust axis x_b (the weak axis, see BC_HF_R_RATE_X).
  BC_HF_Q_ATT:
    type: float
    default: 20.0
    min: 0.0
    max: 1000.0
    unit: 1/rad^2
    description: hf-mpc attitude-error weight.
  BC_HF_R_RATE:
    type: float
    default: 1.0
    min: 0.001
    max: 1000.0
    unit: s^2/rad^2
    description: hf-mpc input weight on the pitch and yaw rates (about y_b, z_b).
  BC_HF_R_RATE_X:
    type: float
    default: 5.0
    min: 0.001
    max: 1000.0
    unit: s^2/rad^2
    description: hf-mpc input weight on the rate about the thrust axis x_b (the axis with only propeller drag torque; with two motors at idle it barely responds).
  BC_LT_PITCH:
    type: float
    default: 15.0
    min: 5.0
    max: 60.0
    unit: deg
    description: linear-transition level-flight pitch of the thrust axis above the horizon.
