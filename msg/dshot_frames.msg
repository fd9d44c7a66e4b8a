# SPDX-License-Identifier: BSD-3-Clause
# DShot600 frames sent to the four ESCs (SITL backend: read by the plant).
uint64 timestamp            # [us]
uint32 clamp_count          # non-finite or out-of-range demands clamped so far
uint16[4] frame             # 16-bit DShot frames (11-bit value, telemetry bit, 4-bit CRC)
