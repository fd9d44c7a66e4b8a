# SPDX-License-Identifier: BSD-3-Clause
module_name: vehicle
# The airframe as the firmware believes it to be (mass, inertia, motor geometry and curve).
# Shared by the MPC, the rate controller, the mixer and the DShot output. No aerodynamics:
# the stack is aerodynamic-prior-free.
parameters:
  VEH_MASS:
    type: float
    default: 2.0
    min: 0.1
    max: 50.0
    unit: kg
    description: Vehicle mass.
  VEH_IXX:
    type: float
    default: 0.01715066
    min: 0.0001
    max: 10.0
    unit: kg m^2
    description: Inertia about the thrust axis x_b.
  VEH_IYY:
    type: float
    default: 0.01818037
    min: 0.0001
    max: 10.0
    unit: kg m^2
    description: Inertia about the wing axis y_b.
  VEH_IZZ:
    type: float
    default: 0.01987597
    min: 0.0001
    max: 10.0
    unit: kg m^2
    description: Inertia about z_b.
  VEH_ARM_Y:
    type: float
    default: 0.23
    min: 0.01
    max: 2.0
    unit: m
    description: Lateral motor displacement d_y.
  VEH_ARM_Z:
    type: float
    default: 0.30
    min: 0.01
    max: 2.0
    unit: m
    description:
      short: "Motor displacement toward the belly d_z."
      long: "The upper and lower motor pairs are 2 d_z apart. The default stands in for the paper's inclined motor layout, which makes the aerodynamic pitching moment negligible; smaller values leave less pitch-up and x_b authority in level flight (docs/control_design.md). Must match the airframe (SIM_ARM_Z in the SITL)."
  VEH_CM:
    type: float
    default: 0.016
    min: 0.0
    max: 0.2
    unit: m
    description: Propeller drag torque per newton of thrust c_M.
  VEH_MOT_MAX_N:
    type: float
    default: 12.0
    min: 0.5
    max: 100.0
    unit: N
    description: Thrust of one motor at full throttle.
  VEH_MOT_QUAD_K:
    type: float
    default: 0.7
    min: 0.0
    max: 1.0
    description: Quadratic share of the motor thrust curve.
  VEH_MOT_TAU:
    type: float
    default: 0.076
    min: 0.005
    max: 0.5
    unit: s
    description: Motor thrust time constant (first order).
  VEH_IDLE_THR:
    type: float
    default: 0.05
    min: 0.0
    max: 0.3
    description: Armed idle throttle (0..1).
