# SPDX-License-Identifier: BSD-3-Clause
module_name: work_queue_status
# Real-time execution of the work queues on a board (apflight, apflight-sitl --realtime).
parameters:
  WQ_STATUS_HZ:
    type: float
    default: 1.0
    min: 0.1
    max: 10.0
    unit: Hz
    description: Rate at which every work item's statistics are published (and so logged).
  WQ_INNER_HZ:
    type: float
    default: 400.0
    min: 50.0
    max: 4000.0
    unit: Hz
    description: IMU rate; the estimator and the rate loop run once per IMU sample, so their period jitter is measured against this rate.
  WQ_CPU_RATE:
    type: int32
    default: -1
    min: -1
    max: 255
    description: CPU the rate_ctrl queue thread is pinned to (-1 any CPU).
  WQ_CPU_EST:
    type: int32
    default: -1
    min: -1
    max: 255
    description: CPU the estimator queue thread is pinned to (-1 any CPU).
  WQ_CPU_MPC:
    type: int32
    default: -1
    min: -1
    max: 255
    description: CPU the mpc queue thread is pinned to (-1 any CPU).
  WQ_CPU_LP:
    type: int32
    default: -1
    min: -1
    max: 255
    description: CPU the lp_default and lp_planner queue threads are pinned to (-1 any CPU).
  WQ_CPU_LOG:
    type: int32
    default: -1
    min: -1
    max: 255
    description: CPU the logger queue thread is pinned to (-1 any CPU).
