# SPDX-License-Identifier: BSD-3-Clause
# A command to the vehicle (from the ground station over DDS, the CLI or the simulator script).
# QUEUE_LENGTH 4
# MAX_INSTANCES 2
# One instance per link that sends commands (the DDS bridge, the MAVLink link), each claimed
# on first publish; the CLI and the simulator script publish on instance 0 when no link runs.
# SHARED_WRITERS
# Instance 0 can have two writers: a link that claimed it first and the CLI or the script.
uint64 timestamp            # [us]
float64[4] param            # command parameters (meaning per command)
uint32 sequence             # echoed in vehicle_command_ack
uint16 command              # CMD_* below
uint8 source                # SOURCE_* below
uint16 CMD_ARM = 1
uint16 CMD_DISARM = 2
uint16 CMD_TAKEOFF = 3          # param[0]: height above ground [m] (0: default)
uint16 CMD_MISSION_START = 4    # fly the loaded trajectory
uint16 CMD_HOLD = 5
uint16 CMD_LAND = 6
uint16 CMD_LINK_HEARTBEAT = 7   # offboard link keep-alive
uint16 CMD_GOTO = 9               # replan to param[0..2] = N, E, D [m] and hold there (planner module)
uint16 CMD_RETURN = 10            # replan back to the first mission's start point and hold (planner module)
uint16 CMD_INJECT_FAILURE = 8   # test only, needs SYS_FAILURE_EN: param[0] FAILURE_UNIT_*, [1] FAILURE_TYPE_*, [2] cycles
uint8 FAILURE_UNIT_MPC = 1      # the MPC module's solver
uint8 FAILURE_TYPE_FAIL = 1     # the solve reports failure (its result is discarded)
uint8 FAILURE_TYPE_SLOW = 2     # the solve overruns its 50 Hz deadline: no output that cycle
uint8 SOURCE_INTERNAL = 0
uint8 SOURCE_CLI = 1
uint8 SOURCE_OFFBOARD = 2
