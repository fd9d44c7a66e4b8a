# SPDX-License-Identifier: BSD-3-Clause
module_name: estimator
parameters:
  EST_SOURCE:
    type: int32
    default: 0
    min: 0
    max: 1
    description: State source. 0 = EKF on the sensors; 1 = simulator ground truth (SITL controller studies only).
  EKF_GYR_NOISE:
    type: float
    default: 0.003
    min: 0.0001
    max: 0.1
    unit: rad/s/sqrt(Hz)
    description: Gyro angle random walk used for process noise.
  EKF_ACC_NOISE:
    type: float
    default: 0.03
    min: 0.001
    max: 1.0
    unit: m/s^2/sqrt(Hz)
    description: Accelerometer velocity random walk used for process noise.
  EKF_GNSS_DELAY:
    type: float
    default: 0.15
    min: 0.0
    max: 0.5
    unit: s
    description: Fusion horizon behind the newest IMU sample; must cover the GNSS latency.
  EKF_GNSS_GATE:
    type: float
    default: 16.27
    min: 1.0
    max: 1000.0
    description: Chi-square gate for GNSS position and velocity (3 dof; 16.27 = 99.9 %).
  EKF_MAG_DECL:
    type: float
    default: 0.0
    min: -3.1416
    max: 3.1416
    unit: rad
    description: Magnetic declination, east positive.
  EKF_MAG_INCL:
    type: float
    default: 1.15
    min: -1.5708
    max: 1.5708
    unit: rad
    description: Magnetic inclination, down positive.
  WND_EN:
    type: int32
    default: 1
    min: 0
    max: 1
    description: Onboard wind estimate from the lateral specific force (and the pitot, if fitted). 0 = the controllers see no wind (the paper's wind-free assumption).
  WND_ACC_NOISE:
    type: float
    default: 0.4
    min: 0.01
    max: 10.0
    unit: m/s^2
    description: 1-sigma of the 50 ms mean lateral specific force about the side-force law (sensor noise, turbulence, model error).
  WND_RW:
    type: float
    default: 0.05
    min: 0.0001
    max: 5.0
    unit: m/s/sqrt(s)
    description: Wind random walk (how fast the mean wind may change).
  WND_K0:
    type: float
    default: 0.02
    min: 0.0001
    max: 1.0
    unit: 1/m
    description: Initial guess of the side-force gain k (f_y = -k V_a v_a,y); learnt in flight, only the convergence speed depends on it.
  WND_V_MIN:
    type: float
    default: 7.0
    min: 1.0
    max: 50.0
    unit: m/s
    description: Airspeed above which the lateral force is fused (wing-borne flight).
  WND_STD_OK:
    type: float
    default: 0.7
    min: 0.05
    max: 10.0
    unit: m/s
    description: The estimate is valid when both horizontal 1-sigmas are below this.
  WND_MAX:
    type: float
    default: 20.0
    min: 1.0
    max: 60.0
    unit: m/s
    description: Largest believable wind; a larger estimate resets the filter to its prior.
  WND_ASPD_NOISE:
    type: float
    default: 0.5
    min: 0.01
    max: 10.0
    unit: m/s
    description: 1-sigma of the pitot airspeed about the air velocity along x_b.
