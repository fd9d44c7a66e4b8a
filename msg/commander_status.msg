# SPDX-License-Identifier: BSD-3-Clause
# Commander state: arming, navigation state, failsafes, and what the control stack should fly.
# Published on every change and at 5 Hz.
uint64 timestamp            # [us]
uint64 state_entered_us     # when the current nav_state was entered [us]
uint64 mission_start_us     # trajectory time zero of the active mission [us]
float64[3] hold_position_m  # NED position held in NAV_HOLD (MPC hover reference) [m]
float32 vertical_speed_down_mps  # CONTROL_HOVER with VERTICAL_SPEED: commanded descent rate (+ down) [m/s]
float32 takeoff_target_down_m    # NED down coordinate the take-off climbs to [m]
float32 home_down_m              # NED down coordinate of the take-off point (latched at arming) [m]
uint32 transition_count
uint32 trajectory_id        # id of the trajectory the mission flies
uint8 nav_state             # NAV_* below
uint8 previous_nav_state
uint8 last_reason           # commander TransitionReason of the last transition
uint8 failsafe              # FAILSAFE_* bits active
uint8 control_source        # CONTROL_* below
uint8 vertical_mode         # VERTICAL_* below (CONTROL_HOVER only)
bool armed
bool trajectory_loaded
bool mission_complete
uint8 NAV_DISARMED = 0
uint8 NAV_ARMED = 1
uint8 NAV_TAKEOFF = 2
uint8 NAV_HOLD = 3
uint8 NAV_MISSION = 4
uint8 NAV_LAND = 5
uint8 FAILSAFE_MPC = 1
uint8 FAILSAFE_ESTIMATOR = 2
uint8 FAILSAFE_LINK = 4
uint8 CONTROL_MOTORS_OFF = 0
uint8 CONTROL_IDLE = 1
uint8 CONTROL_HOVER = 2
uint8 CONTROL_MPC = 3
uint8 VERTICAL_HOLD_ALTITUDE = 0
uint8 VERTICAL_SPEED = 1
