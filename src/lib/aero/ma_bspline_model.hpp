// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Wind-tunnel wing at all angles of attack (sitl/airframes/ma_bspline.yaml):
//   F_B = scale_factor V^2 cos(beta) [Cx(alpha), 0, Cz(alpha)],
//   M_B = scale_factor V^2 cos(beta) [0, Cm(alpha), 0]   (optional; none in the bundled file),
// Cx, Cz (dimensionless) and Cm (metres: the moment arm times the coefficient, c_ref C_m) clamped
// cubic B-splines over alpha in [-pi, pi]. Stall break near 15-20 deg and post-stall plateaus.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/bspline.hpp"

namespace apflight::aero {

struct MaBsplineParams {
  double scale_factor = 0.0;  // N s^2 / m^2 per unit coefficient
  std::vector<double> cx_knots_rad, cx_coefs;
  std::vector<double> cz_knots_rad, cz_coefs;
  std::vector<double> cm_knots_rad, cm_coefs;  // both empty: no pitching moment
};

class MaBsplineModel final : public AeroModel {
 public:
  // Every spline given must pass ClampedCubicBSpline::create and span [-pi, pi] (to 1e-9 rad);
  // scale_factor finite. Otherwise nullptr and *error starts with the offending spline's name
  // ("cx: ", "cz: ", "cm: ") or "scale_factor: ".
  static std::unique_ptr<MaBsplineModel> create(const MaBsplineParams& params, std::string* error);

  AeroWrench wrench(const Eigen::Vector3d& v_air_b_mps) const override;
  const char* name() const override { return "ma_bspline"; }

  // The splines, dimensionless; F_B / (V^2 cos(beta)) = scale_factor [cx, 0, cz].
  double cx(double alpha_rad) const { return cx_.evaluate(alpha_rad); }
  double cz(double alpha_rad) const { return cz_.evaluate(alpha_rad); }
  // M_By / (V^2 cos(beta)) = scale_factor cm, metres; 0 without a moment spline.
  double cm(double alpha_rad) const { return cm_ ? cm_->evaluate(alpha_rad) : 0.0; }
  double scale_factor() const { return scale_factor_; }

 private:
  MaBsplineModel(double scale_factor, ClampedCubicBSpline cx, ClampedCubicBSpline cz,
                 std::optional<ClampedCubicBSpline> cm)
      : scale_factor_(scale_factor), cx_(std::move(cx)), cz_(std::move(cz)), cm_(std::move(cm)) {}
  double scale_factor_;
  ClampedCubicBSpline cx_;
  ClampedCubicBSpline cz_;
  std::optional<ClampedCubicBSpline> cm_;
};

}  // namespace apflight::aero
