# SPDX-License-Identifier: BSD-3-Clause
# PX4's battery_status (the fields Flight Review's power plot and QGroundControl read): the
# power module's reading of the flight battery. In SITL from the simulated pack (sitl/battery).
uint64 timestamp            # [us]
float32 voltage_v           # at the terminals, under load [V]
float32 current_a           # drawn, positive when discharging [A]
float32 discharged_mah      # charge drawn since start-up [mAh]
float32 remaining           # state of charge, 0 (empty) .. 1 (full)
uint16 capacity             # [mAh]
uint8 cell_count
bool connected
