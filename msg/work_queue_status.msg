# SPDX-License-Identifier: BSD-3-Clause
# Run-time statistics of one work item since start-up, one message per item every
# 1/WQ_STATUS_HZ (work_queue_status module). Wall-clock measurements: kept out of lockstep logs.
# QUEUE_LENGTH 32
uint64 timestamp            # [us]
char[16] queue              # work queue name, NUL-terminated
char[24] item               # work item name, NUL-terminated
float32 nominal_rate_hz     # from its interval or nominal period (0: event-driven)
float32 rate_hz             # measured: runs per second between the first and last start
uint64 runs
float32 run_mean_us
float32 run_max_us
float32 latency_p99_us      # start minus due (timer) or ready time, 99th percentile
float32 jitter_p99_us       # |start-to-start period - nominal period|, 99th percentile
float32 jitter_max_us
uint64 deadline_misses
uint64 coalesced            # runs requested while one was pending (an input skipped)
