# SPDX-License-Identifier: BSD-3-Clause
# Test topic for the bus itself: exactly 1024 bytes, with a checksum for torn-read detection.
# MAX_INSTANCES 2
uint64 timestamp            # [us]
uint64 sequence
uint32[251] data
uint32 checksum
