# SPDX-License-Identifier: BSD-3-Clause
module_name: planner
parameters:
  PLN_LEAD_S:
    type: float
    default: 0.5
    min: 0.1
    max: 5.0
    unit: s
    description: A replan in flight takes over from the active reference this long after the request arrived (it covers the planning time).
  PLN_MAX_MS:
    type: float
    default: 250.0
    min: 0.001
    max: 5000.0
    unit: ms
    description: A plan whose optimisation takes longer is refused (the flight in progress continues).
  PLN_VIOL_MAX:
    type: float
    default: 0.05
    min: 0.0
    max: 1.0
    description: A plan that exceeds a speed, acceleration or body-rate bound by more than this fraction (1 kHz check) is refused.
