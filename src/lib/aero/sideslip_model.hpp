// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Lateral-directional (sideslip) wrench of the tail-sitter's fins, body and wing, for the
// airframe models whose data have none (phi_theory: Phi has a zero y row; ma_bspline: a
// symmetric wing-section fit). lyu_global keeps its own CY, Cl, Cn. The coefficients and their
// provenance (classical stability-derivative estimates, compared with lyu_global's
// identification) are in sitl/airframes/README.md, "Sideslip model".
//
// Frame B (x thrust axis, y right wing, z belly), v_B the air-relative velocity, V = |v_B|,
// beta = asin(v_By / V), q = 0.5 rho V^2, S, b the reference area and span:
//   side force  F_By = q S [ C_Y_beta sin(b) cos(b) - C_Y_90 sin(b) |sin(b)| ]
//   yaw moment  M_Bz = q S b [ C_n_beta sin(b) cos(b) + C_n_90 sin(b) |sin(b)| ]
//   roll moment M_Bx = k_l b sin(b) F_Bz,wing
// The first two are the normal force of the fins and body, plates in the x-z plane whose
// incidence is beta at every alpha: a potential (linear) term, sin(b) cos(b), and a crossflow
// (Allen-Perkins / Polhamus vortex-lift form) term, sin(b) |sin(b)|, that is the broadside drag
// at beta = +-90 deg (hover with the wind along the span). The roll moment is the airframe
// model's own normal force F_Bz displaced spanwise towards the windward tip by k_l b sin(beta):
// the swept wing's dihedral effect, C_l_beta = -k_l C_N (DATCOM: C_l_beta proportional to C_L),
// which reverses with the lift and, at a stalled wing, is the centre-of-pressure shift.
// In velocity components (no angles, hence no 0.5 m/s threshold, continuous everywhere):
//   q sin(b) cos(b) = 0.5 rho v_y |v_xz|,  q sin(b) |sin(b)| = 0.5 rho v_y |v_y|,
//   sin(b) = v_y / V.
// Zero at beta = 0 (v_y = 0), odd in beta, bounded at beta = +-90 deg, dissipative for
// C_Y_beta <= 0 (F_By v_y <= 0).
#include <Eigen/Core>
#include <memory>
#include <string>

#include "aero/aero_model.hpp"

namespace apflight::aero {

// Defaults: the 2.0 kg, 1.10 m span tail-sitter of sitl/airframes/README.md.
struct SideslipParams {
  double air_density_kg_per_m3 = 1.225;     // ISA sea level
  double reference_area_m2 = 0.25;          // S
  double reference_span_m = 1.10;           // b
  double side_force_slope_per_rad = -0.38;  // C_Y_beta (< 0: opposes the sideslip)
  double side_force_broadside = 0.22;       // C_Y_90 >= 0: |C_Y| at beta = 90 deg
  double yaw_moment_slope_per_rad = 0.030;  // C_n_beta (> 0: weathercock stable)
  double yaw_moment_broadside = 0.012;      // C_n_90: C_n at beta = 90 deg
  double roll_centre_shift = 0.075;         // k_l (> 0: C_l_beta = -k_l C_N, stable dihedral)
};

// nullptr if usable (every value finite, rho, S, b > 0, C_Y_90 >= 0), else what is wrong.
const char* sideslip_params_error(const SideslipParams& params);

// The sideslip wrench at air velocity v (sanitised as in air_angles.hpp: non-finite gives zero,
// magnitudes saturated at kMaxAirspeedMps), given the base model's normal force F_Bz at the
// same v. Allocation-free.
AeroWrench sideslip_wrench(const SideslipParams& params, const Eigen::Vector3d& v_air_b_mps,
                           double wing_normal_force_b_n);

// A base airframe model plus the sideslip wrench (what load_airframe gives for phi_theory and
// ma_bspline). name() is the base model's.
class SideslipAirframe final : public AeroModel {
 public:
  // nullptr and *error set for a null base or unusable parameters.
  static std::unique_ptr<SideslipAirframe> create(std::unique_ptr<AeroModel> base,
                                                  const SideslipParams& params, std::string* error);

  AeroWrench wrench(const Eigen::Vector3d& v_air_b_mps) const override;
  const char* name() const override { return base_->name(); }
  const AeroModel& base() const { return *base_; }
  const SideslipParams& params() const { return params_; }

 private:
  SideslipAirframe(std::unique_ptr<AeroModel> base, const SideslipParams& params)
      : base_(std::move(base)), params_(params) {}
  std::unique_ptr<AeroModel> base_;
  SideslipParams params_;
};

}  // namespace apflight::aero
