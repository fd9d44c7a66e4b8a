# SPDX-License-Identifier: BSD-3-Clause
# A human-readable event (commander transitions, warnings), logged as ULog 'L' messages.
# QUEUE_LENGTH 8
uint64 timestamp            # [us]
char[112] text              # NUL-terminated
uint8 severity              # ULog/syslog level: 0 emergency .. 3 error, 4 warning, 6 info, 7 debug
