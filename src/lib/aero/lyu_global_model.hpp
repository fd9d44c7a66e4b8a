// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Global (all-attitude) model of a quadrotor tail-sitter (sitl/airframes/lyu_global.json).
// q = 0.5 rho V^2; each coefficient C in {CL, CD, CY, Cl, Cm, Cn} is k_C . r_C(alpha, beta), the
// regressor r_C a sequence of basis blocks each multiplied by a blending window
//   w(alpha; a1, k1, a2, k2) = 1 - 1/(1 + exp(k1 (alpha - a1))) - 1/(1 + exp(-k2 (alpha - a2))).
// The block/window layout of every vector is fixed here (lyu_global_model.cpp) exactly as in
// sitl/airframes/README.md; the file supplies rho and the six vectors.
// F_S = q [-CD, CY, -CL] in the stability frame, F_B = [[ca,0,-sa],[0,1,0],[sa,0,ca]] F_S;
// M_B = q [0, Cm, 0] (the reference simulator's choice), or q [Cl, Cm, Cn] with
// LyuGlobalOptions::roll_yaw_moments, optionally without the beta-even parts of Cl and Cn (their
// values at zero sideslip, which a symmetric airframe does not have; the SITL plant's choice,
// see sitl/airframes/README.md).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/air_angles.hpp"

namespace apflight::aero {

struct LyuGlobalParams {
  double rho_kg_per_m3 = 0.0;
  // Dimensional coefficient vectors (wing area folded in), sizes 24, 24, 13, 18, 18, 12.
  std::vector<double> k_lift, k_drag, k_side, k_roll, k_pitch, k_yaw;
};

struct LyuGlobalOptions {
  bool roll_yaw_moments = false;  // false: M_B = q [0, Cm, 0] as the reference simulator
  // With roll_yaw_moments: also the beta-even blocks of Cl and Cn (B, B1, B3: cos^2(beta) times
  // their value at beta = 0). false: only the odd N_Y blocks, the moments due to sideslip.
  bool roll_yaw_offsets = true;
};

// Coefficients (m^2, area folded in): force = q * coefficient, moment = q * coefficient.
struct LyuCoefficients {
  double lift = 0.0;   // CL
  double drag = 0.0;   // CD
  double side = 0.0;   // CY
  double roll = 0.0;   // Cl
  double pitch = 0.0;  // Cm
  double yaw = 0.0;    // Cn
};

class LyuGlobalModel final : public AeroModel {
 public:
  static constexpr std::array<int, 6> kVectorSizes = {24, 24, 13, 18, 18, 12};  // L D Y l m n

  // rho finite and > 0, every vector of its size and finite; otherwise nullptr and *error.
  static std::unique_ptr<LyuGlobalModel> create(const LyuGlobalParams& params, std::string* error,
                                                const LyuGlobalOptions& options = {});

  AeroWrench wrench(const Eigen::Vector3d& v_air_b_mps) const override;
  const char* name() const override { return "lyu_global"; }

  // All six coefficients at (alpha, beta). alpha is wrapped to [-pi, pi], beta clamped to
  // [-pi/2, pi/2]; non-finite angles are taken as 0.
  LyuCoefficients coefficients(double alpha_rad, double beta_rad) const;
  double rho_kg_per_m3() const { return rho_kg_per_m3_; }
  const LyuGlobalOptions& options() const { return options_; }

  // Layout sizes (exposed for tests): coefficient count and distinct sigmoid edges.
  static constexpr int kNumCoefficientValues = 24 + 24 + 13 + 18 + 18 + 12;
  static constexpr int kMaxEdges = 32;

 private:
  LyuGlobalModel() = default;
  // Coefficients in the order lift, drag, side, pitch, roll, yaw (the last two only if
  // with_roll_yaw); alpha in [-pi, pi], beta in [-pi/2, pi/2].
  // with_roll_yaw_offsets: also the beta-even blocks of roll and yaw.
  void evaluate(const AirFlow& flow, bool with_roll_yaw, bool with_roll_yaw_offsets,
                double out[6]) const;

  double rho_kg_per_m3_ = 0.0;
  LyuGlobalOptions options_;
  std::array<double, kNumCoefficientValues> k_{};  // concatenated in layout order
  std::array<double, kMaxEdges> edge_scale_{};     // exp(-k a) of each sigmoid edge
};

}  // namespace apflight::aero
