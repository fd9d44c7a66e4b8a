// SPDX-License-Identifier: BSD-3-Clause
#include "aero/phi_theory_model.hpp"

#include "aero/air_angles.hpp"

namespace apflight::aero {

std::unique_ptr<PhiTheoryModel> PhiTheoryModel::create(const PhiTheoryParams& params,
                                                       std::string* error) {
  if (!params.phi_n_s2_per_m2.allFinite()) {
    if (error) *error = "phi: non-finite coefficient";
    return nullptr;
  }
  return std::unique_ptr<PhiTheoryModel>(new PhiTheoryModel(params));
}

AeroWrench PhiTheoryModel::wrench(const Eigen::Vector3d& v_air_b_mps) const {
  AeroWrench out;
  Eigen::Vector3d v;
  if (!sanitize_air_velocity(v_air_b_mps, &v)) return out;
  out.force_b_n = params_.phi_n_s2_per_m2 * v * v.norm();
  return out;
}

}  // namespace apflight::aero
