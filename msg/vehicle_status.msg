# Commander state: arming, navigation state, failsafes. Published on every change and at 5 Hz.
uint64 timestamp            # [us]
uint64 state_entered_us     # when the current nav_state was entered [us]
uint32 transition_count
uint8 nav_state             # NAV_* below
uint8 previous_nav_state
uint8 last_reason           # REASON_* of the last transition
uint8 failsafe              # FAILSAFE_* bits active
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
