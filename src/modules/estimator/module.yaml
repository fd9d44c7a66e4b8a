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
