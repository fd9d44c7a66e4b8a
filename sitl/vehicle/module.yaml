# SPDX-License-Identifier: BSD-3-Clause
module_name: sitl
parameters:
  SIM_PHYS_RATE:
    type: float
    default: 800.0
    min: 400.0
    max: 20000.0
    unit: Hz
    description:
      short: "Physics step rate of the plant."
      long: "A multiple of the 400 Hz IMU rate. 800 Hz stays within 1e-4 m of a fine RK4 reference over a 3 s manoeuvre; 2 kHz within 3e-5 m at twice the cost."
  SIM_MASS:
    type: float
    default: 2.0
    min: 0.1
    max: 50.0
    unit: kg
    description: Plant truth. Vehicle mass (an airframe file's vehicle section replaces it; the firmware believes VEH_MASS).
  SIM_IXX:
    type: float
    default: 0.01715066
    min: 0.0001
    max: 10.0
    unit: kg m^2
    description: Plant truth. Inertia about the thrust axis x_b.
  SIM_IYY:
    type: float
    default: 0.01818037
    min: 0.0001
    max: 10.0
    unit: kg m^2
    description: Plant truth. Inertia about the wing axis y_b.
  SIM_IZZ:
    type: float
    default: 0.01987597
    min: 0.0001
    max: 10.0
    unit: kg m^2
    description: Plant truth. Inertia about z_b.
  SIM_MOT_TAU:
    type: float
    default: 0.076
    min: 0.005
    max: 0.5
    unit: s
    description: Plant truth. First-order motor thrust time constant.
  SIM_MOT_MAX_N:
    type: float
    default: 12.0
    min: 1.0
    max: 50.0
    unit: N
    description: Plant truth. Thrust of one motor at full throttle.
  SIM_MOT_QUAD_K:
    type: float
    default: 0.7
    min: 0.0
    max: 1.0
    description: Plant truth. Quadratic share of the motor thrust curve.
  SIM_ARM_Y:
    type: float
    default: 0.23
    min: 0.01
    max: 1.0
    unit: m
    description: Plant truth. Lateral motor displacement d_y.
  SIM_ARM_Z:
    type: float
    default: 0.30
    min: 0.01
    max: 1.0
    unit: m
    description:
      short: "Plant truth. Motor displacement toward the belly d_z."
      long: "The upper and lower motor pairs are 2 d_z apart. The default stands in for the paper's inclined motor layout, which makes the aerodynamic pitching moment negligible; smaller values leave less pitch-up and x_b authority in level flight (docs/control_design.md). The firmware's value is VEH_ARM_Z."
  SIM_CM:
    type: float
    default: 0.016
    min: 0.0
    max: 0.1
    unit: m
    description: Plant truth. Propeller drag torque per newton of thrust c_M.
  SIM_DSHOT_TOUT:
    type: float
    default: 0.05
    min: 0.005
    max: 1.0
    unit: s
    description: A motor without a valid DShot frame for longer spins down.
  SIM_PITOT_EN:
    type: int32
    default: 0
    min: 0
    max: 1
    description: Plant truth. The vehicle carries a pitot-static airspeed sensor along x_b (sensor_airspeed, 50 Hz; sitl/sensors/airspeed.hpp). Most tail-sitters carry none.
  SIM_BAT_CELLS:
    type: int32
    default: 4
    min: 1
    max: 14
    description: Plant truth. LiPo cells in series of the flight battery (4S 16.8 V full).
  SIM_BAT_CAP:
    type: float
    default: 5000.0
    min: 10.0
    max: 50000.0
    unit: mAh
    description: Plant truth. Capacity of the flight battery.
  SIM_BAT_R:
    type: float
    default: 0.025
    min: 0.001
    max: 1.0
    unit: Ohm
    description: Plant truth. Internal resistance of the whole pack (the voltage sags by R I under load).
  SIM_BAT_AVI_W:
    type: float
    default: 15.0
    min: 0.0
    max: 200.0
    unit: W
    description: Plant truth. Power of the avionics (companion computer, radio, sensors) drawn besides the motors.
  SIM_PROP_D:
    type: float
    default: 0.254
    min: 0.05
    max: 1.0
    unit: m
    description: Plant truth. Propeller diameter, for the rotors' electrical power (momentum theory).
  SIM_PWR_EFF:
    type: float
    default: 0.5
    min: 0.1
    max: 1.0
    description: Plant truth. Rotor figure of merit times motor and ESC efficiency (electrical power = ideal induced power / this).
