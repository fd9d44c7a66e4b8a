// SPDX-License-Identifier: BSD-3-Clause
#include "aero/ma_bspline_model.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include "aero/air_angles.hpp"

namespace apflight::aero {

namespace {
// The files store +-pi to 15 digits; anything further off is a different domain.
constexpr double kDomainToleranceRad = 1e-9;

std::optional<ClampedCubicBSpline> make_spline(const char* field, const std::vector<double>& knots,
                                               const std::vector<double>& coefs,
                                               std::string* error) {
  std::string why;
  auto spline = ClampedCubicBSpline::create(knots, coefs, &why);
  if (!spline) {
    if (error) *error = std::string(field) + ": " + why;
    return std::nullopt;
  }
  if (std::abs(spline->domain_min() + std::numbers::pi) > kDomainToleranceRad ||
      std::abs(spline->domain_max() - std::numbers::pi) > kDomainToleranceRad) {
    if (error) {
      *error = std::string(field) + ": knots span [" + std::to_string(spline->domain_min()) + ", " +
               std::to_string(spline->domain_max()) + "], expected [-pi, pi]";
    }
    return std::nullopt;
  }
  return spline;
}
}  // namespace

std::unique_ptr<MaBsplineModel> MaBsplineModel::create(const MaBsplineParams& params,
                                                       std::string* error) {
  if (!std::isfinite(params.scale_factor)) {
    if (error) *error = "scale_factor: not finite";
    return nullptr;
  }
  auto cx = make_spline("cx", params.cx_knots_rad, params.cx_coefs, error);
  if (!cx) return nullptr;
  auto cz = make_spline("cz", params.cz_knots_rad, params.cz_coefs, error);
  if (!cz) return nullptr;
  std::optional<ClampedCubicBSpline> cm;
  if (!params.cm_knots_rad.empty() || !params.cm_coefs.empty()) {
    cm = make_spline("cm", params.cm_knots_rad, params.cm_coefs, error);
    if (!cm) return nullptr;
  }
  return std::unique_ptr<MaBsplineModel>(
      new MaBsplineModel(params.scale_factor, std::move(*cx), std::move(*cz), std::move(cm)));
}

AeroWrench MaBsplineModel::wrench(const Eigen::Vector3d& v_air_b_mps) const {
  AeroWrench out;
  Eigen::Vector3d v;
  if (!sanitize_air_velocity(v_air_b_mps, &v)) return out;
  const AirFlow flow = air_flow(v);
  const double speed = flow.angles.airspeed_mps;
  const double gain = scale_factor_ * speed * speed * flow.cos_beta;
  out.force_b_n.x() = gain * cx_.evaluate(flow.angles.alpha_rad);
  out.force_b_n.z() = gain * cz_.evaluate(flow.angles.alpha_rad);
  if (cm_) out.moment_b_nm.y() = gain * cm_->evaluate(flow.angles.alpha_rad);
  return out;
}

}  // namespace apflight::aero
