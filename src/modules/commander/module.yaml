# SPDX-License-Identifier: BSD-3-Clause
module_name: commander
parameters:
  COM_TKO_HEIGHT:
    type: float
    default: 5.0
    min: 0.5
    max: 100.0
    unit: m
    description: Take-off height above the take-off point when the command gives none.
  COM_TKO_SPEED:
    type: float
    default: 1.5
    min: 0.2
    max: 5.0
    unit: m/s
    description: Climb speed during take-off.
  COM_LAND_SPEED:
    type: float
    default: 0.7
    min: 0.1
    max: 3.0
    unit: m/s
    description: Descent speed during landing.
  COM_MIS_DIST:
    type: float
    default: 1.5
    min: 0.1
    max: 50.0
    unit: m
    description: A mission starts only if the trajectory starts within this distance of the vehicle.
  COM_MPC_LAND_T:
    type: float
    default: 5.0
    min: 0.5
    max: 60.0
    unit: s
    description: MPC failed or stale for this long in hold or mission -> land.
  COM_LINK_ACT:
    type: int32
    default: 1
    min: 0
    max: 2
    description: Offboard link lost during a mission. 0 continue, 1 hold, 2 land.
  COM_LINK_TOUT:
    type: float
    default: 2.0
    min: 0.2
    max: 60.0
    unit: s
    description: Offboard link considered lost after this long without a heartbeat (once one was seen).
  COM_HOLD_HB_V:
    type: float
    default: 1.5
    min: 0.2
    max: 10.0
    unit: m/s
    description: A hold entered from the mission faster than this (or after an MPC failure) is flown by the hover controller and handed to the MPC below this speed.
  COM_DISARM_LAND:
    type: float
    default: 1.0
    min: 0.1
    max: 30.0
    unit: s
    description: Disarm after being landed this long in land.
  COM_MPC_TOUT:
    type: float
    default: 0.06
    min: 0.02
    max: 1.0
    unit: s
    description: An MPC command older than this is stale (3 MPC periods at 50 Hz).
  SYS_FAILURE_EN:
    type: bool
    default: false
    description: Accept failure injection commands (vehicle_command CMD_INJECT_FAILURE, for SITL fault tests); never enable on a vehicle that flies people or property.
  BAT_LOW_THR:
    type: float
    default: 0.15
    min: 0.05
    max: 0.5
    description: Battery state of charge (battery_status.remaining) at which the commander warns "battery low" (log_message, STATUSTEXT); as PX4's BAT_LOW_THR. A warning only.
    in_flight: true
  BAT_CRIT_THR:
    type: float
    default: 0.07
    min: 0.01
    max: 0.5
    description: Battery state of charge at which the commander warns "battery critical"; as PX4's BAT_CRIT_THR. A warning only (no return or landing is triggered).
    in_flight: true
