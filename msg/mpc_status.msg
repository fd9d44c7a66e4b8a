# SPDX-License-Identifier: BSD-3-Clause
# Outcome of each MPC cycle (deterministic fields only; wall-clock timing is in mpc_timing).
uint64 timestamp            # [us]
float64 cost
float64 c_z                 # aerodynamic coefficient used in this solve [1/m]
float64 kappa_per_m_rad     # c_z model gain kappa of the model (this solve's, or the next one's) [1/(m rad)]
uint32 failure_count        # consecutive failed cycles
uint16 qp_iterations
uint8 status                # STATUS_* below
uint8 qp_status             # apflight::qp::QpStatus
uint8 STATUS_OK = 0
uint8 STATUS_QP_MAX_ITER = 1
uint8 STATUS_FAILED = 2
uint8 STATUS_NO_TRAJECTORY = 3
uint8 STATUS_NO_STATE = 4
