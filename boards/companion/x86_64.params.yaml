# SPDX-License-Identifier: BSD-3-Clause
# Companion board parameters (every module.yaml default applies unless set here).
# Installed as /etc/apflight/params.yaml; the systemd unit starts apflight with it.
LOG_ENABLE: true
# Four cores: the 400 Hz chain (IMU -> estimator -> rate loop) on CPU 3, the MPC on CPU 2, the
# low-priority queues wherever the kernel puts them. Keep other real-time work off CPUs 2-3.
WQ_CPU_RATE: 3
WQ_CPU_EST: 3
WQ_CPU_MPC: 2
WQ_CPU_LP: -1
WQ_CPU_LOG: -1
WQ_STATUS_HZ: 1.0
