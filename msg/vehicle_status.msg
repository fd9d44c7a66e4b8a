# SPDX-License-Identifier: BSD-3-Clause
# PX4's vehicle_status (the fields Flight Review reads), filled by px4_topics from
# commander_status and trajectory_reference, with PX4's mode numbers and VTOL flags.
uint64 timestamp            # time since system start [us]
uint64 armed_time           # arming time [us] (0: not armed)
uint64 takeoff_time         # take-off time [us] (0: not taken off)
uint64 nav_state_timestamp  # time the current nav_state was entered [us]
uint8 arming_state          # ARMING_STATE_*
uint8 nav_state             # NAVIGATION_STATE_*
uint8 nav_state_user_intention
uint8 vehicle_type          # VEHICLE_TYPE_*: rotary wing in hover and transition to FW, else fixed wing
uint8 system_type           # MAVLink MAV_TYPE
uint8 system_id
uint8 component_id
bool failsafe
bool is_vtol
bool is_vtol_tailsitter
bool in_transition_mode
bool in_transition_to_fw
uint8 ARMING_STATE_DISARMED = 1
uint8 ARMING_STATE_ARMED = 2
uint8 NAVIGATION_STATE_AUTO_MISSION = 3
uint8 NAVIGATION_STATE_AUTO_LOITER = 4
uint8 NAVIGATION_STATE_AUTO_TAKEOFF = 17
uint8 NAVIGATION_STATE_AUTO_LAND = 18
uint8 VEHICLE_TYPE_ROTARY_WING = 1
uint8 VEHICLE_TYPE_FIXED_WING = 2
uint8 MAV_TYPE_VTOL_TAILSITTER_QUADROTOR = 20
