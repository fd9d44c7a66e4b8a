# SPDX-License-Identifier: BSD-3-Clause
# The local slope dc_z/dalpha of the c_z(alpha) curve learnt in flight, at the centre of each
# angle-of-attack bin (aero_estimator::CzSlopeEstimator). The MPC evaluates it at the predicted
# alpha of every stage of its horizon, not only at the current alpha.
uint64 timestamp                  # [us]
float64 alpha_min_rad             # lower edge of bin 0 [rad]
float64 bin_width_rad             # [rad]
uint8 num_bins                    # bins in use (<= 96)
float32[96] slope_per_m_rad       # slope at bin centre i [1/(m rad)]; 0 where not valid
uint8[96] valid                   # 1: enough learnt bins around bin centre i
