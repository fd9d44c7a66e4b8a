# SPDX-License-Identifier: BSD-3-Clause
module_name: logger
parameters:
  LOG_ENABLE:
    type: bool
    default: true
    description: Write a ULog file of the flight.
  LOG_RATE_HZ:
    type: float
    default: 100.0
    min: 1.0
    max: 400.0
    unit: Hz
    description: Rate limit for topics whose profile entry does not set one.
  LOG_BUFFER_KB:
    type: int32
    default: 4096
    min: 64
    max: 65536
    unit: KiB
    description: Size of the logger's ring buffer between the bus and the file writer.
