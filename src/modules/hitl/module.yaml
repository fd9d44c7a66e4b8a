# SPDX-License-Identifier: BSD-3-Clause
module_name: hitl
parameters:
  HIL_SER_BAUD:
    type: int32
    default: 921600
    min: 9600
    max: 921600
    description: Baud rate of the HITL serial link (apflight --hitl DEVICE, apflight-sitl --hitl), 8N1; one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600. Both directions' bytes per second (HIL_SENSOR at the IMU rate, HIL_ACTUATOR_CONTROLS at the rate loop's) are checked against it at start-up.
  HIL_GAP_MS:
    type: float
    default: 20.0
    min: 5.0
    max: 1000.0
    unit: ms
    description: A pause in the HITL IMU stream longer than this is a gap, flagged in hitl_status; no motor command is sent while the newest sample is older.
  HIL_LOST_MS:
    type: float
    default: 200.0
    min: 10.0
    max: 10000.0
    unit: ms
    description: A gap longer than this is a loss of the sensor stream (hitl_status). The commander's own failsafe lands once the estimate is older than 100 ms.
  HIL_GPS_SACC:
    type: float
    default: 0.05
    min: 0.001
    max: 10.0
    unit: m/s
    description: 1-sigma GNSS velocity accuracy given to the estimator for HIL_GPS fixes (HIL_GPS carries no velocity accuracy); the simulator's GNSS model default.
