# SPDX-License-Identifier: BSD-3-Clause
# Onboard horizontal wind estimate (estimator, from the lateral specific force and an optional
# pitot). The air-relative models (c_z estimate, MPC prediction, reference attitude) use
# model_wind_ned_mps, which is zero until the estimate is in use.
uint64 timestamp                # [us]
float64[3] wind_ned_mps         # N, E, D; D is not estimated (0) [m/s]
float64[3] model_wind_ned_mps   # the share the models use: use_weight x ground-speed fade x wind [m/s]
float32[3] wind_variance_m2ps2  # N, E variances and their covariance (N-E) [m^2/s^2]
float32 side_force_gain_per_m   # learnt k of f_y = -k V_a v_a,y [1/m]
float32 airspeed_mps            # |v - wind| (ground speed while not valid) [m/s]
float32 use_weight              # share of the estimate given to the models, ramped [0..1]
float32 lateral_innov_mps2      # last lateral specific-force innovation [m/s^2]
float32 lateral_test_ratio      # innovation^2 / (gate^2 S); > 1 rejected
float32 airspeed_innov_mps      # last pitot innovation [m/s]
float32 airspeed_test_ratio
uint32 fused                    # samples fused
uint32 rejected                 # samples rejected by the innovation gate
uint32 resets                   # resets to the prior (estimate out of bounds or not finite)
bool valid                      # both horizontal 1-sigmas below WND_STD_OK, within WND_MAX
bool in_use                     # the models use it: the span component converged (given the side-force gain)
bool pitot_in_use
bool pitot_failed               # dropped for the rest of the flight (non-finite, stuck, blocked)
