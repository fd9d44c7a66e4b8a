# SPDX-License-Identifier: BSD-3-Clause
# Wall-clock cost of each MPC cycle. Not deterministic, so kept out of lockstep logs.
uint64 timestamp            # [us]
float32 prepare_us          # linearisation + QP build [us]
float32 feedback_us         # QP solve [us]
float32 total_us
