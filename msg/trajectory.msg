# The active trajectory: up to 64 pieces of 7th-order 3-D polynomials (MINCO, minimum snap).
# Piece i covers local time s in [0, duration_s[i]]; p(s) = sum_k c[i][k] s^k with
# coefficients[(i * 8 + k) * 3 + axis], axis in NED.
uint64 timestamp            # [us]
float64[64] duration_s
float64[1536] coefficients  # 64 pieces x 8 coefficients x 3 axes
float64[3] start_position_m # p(0), for the commander's start-distance check [m]
uint32 trajectory_id        # changes with every upload
uint16 piece_count
