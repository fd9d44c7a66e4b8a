# SPDX-License-Identifier: BSD-3-Clause
# Test topic for the bus itself: exactly 64 bytes, with a checksum for torn-read detection.
# QUEUE_LENGTH 4
uint64 timestamp            # [us]
uint64 sequence
uint32[11] data
uint32 checksum             # xor of sequence halves and data, see the bus tests
