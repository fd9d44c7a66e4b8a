# SPDX-License-Identifier: BSD-3-Clause
# The HITL link as the board sees it (hitl module): the sensor stream's state and gaps, the
# frames and the motor commands. Published at 5 Hz and on every change of the stream's state.
# Wall-clock measurements.
uint64 timestamp             # [us]
uint64 longest_gap_us        # longest pause between two IMU samples [us]
uint64 frames_in             # checked MAVLink frames received
uint64 frames_out            # frames sent
uint32 bad_checksum          # frames dropped for a wrong checksum (CRC_EXTRA)
uint32 rejected_samples      # samples with non-finite or impossible values, not published
uint32 gaps                  # IMU stream gaps longer than HIL_GAP_MS (flagged)
uint32 losses                # gaps longer than HIL_LOST_MS (stream lost)
uint32 commands_withheld     # motor commands not sent: the IMU stream was in a gap
uint8 stream_state           # STREAM_* below
uint8 STREAM_NO_DATA = 0
uint8 STREAM_FRESH = 1
uint8 STREAM_GAP = 2
uint8 STREAM_LOST = 3
