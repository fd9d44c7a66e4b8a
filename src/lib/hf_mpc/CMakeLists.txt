# SPDX-License-Identifier: BSD-3-Clause
# High-fidelity MPC baseline (Lu et al. 2024): time-varying error-state MPC along the reference,
# linearised with the true airframe model; solved by the Riccati interior-point QP.
apflight_library(NAME hf_mpc SOURCES hf_mpc.cpp
                 DEPENDS Eigen3::Eigen apflight::qp apflight::model_flatness)
apflight_test(NAME hf_mpc SOURCES test/hf_mpc_test.cpp DEPENDS apflight::hf_mpc)
