# SPDX-License-Identifier: BSD-3-Clause
# Per-motor thrust demands from the allocator.
uint64 timestamp            # [us]
float32[4] thrust_n         # [N]
float32[4] wrench_achieved     # achieved (thrust [N], Mx, My, Mz [N m]) after desaturation
uint8 saturation_mask       # bit 0 thrust, 1 x, 2 y, 3 z moment saturated
bool armed
bool fallback_active        # low-level hover fallback in control (MPC stale or failed)
