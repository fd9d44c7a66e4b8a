// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The board's real-time settings (WQ_* parameters) as work-queue thread options.
#include "work_queue/work_queue.hpp"

namespace apflight::work_queue_status {

// SCHED_FIFO + mlockall as asked, each queue pinned to its WQ_CPU_* CPU (-1: any).
wq::ThreadOptions thread_options_from_params(bool realtime);

// The nominal period of the items run once per IMU sample (WQ_INNER_HZ) [us].
uint64_t inner_loop_period_us();

// The calling thread to SCHED_FIFO above every work queue, as a sensor driver's interrupt is
// (the HITL link's reader, the simulator's sensors). False if the system refuses.
bool raise_to_driver_priority();

}  // namespace apflight::work_queue_status
