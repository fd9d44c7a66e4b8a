// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// phi-theory airframe (sitl/airframes/phi_theory.yaml): F_B = Phi v_B |v_B|, no moment.
// A flat-plate-like wing whose normal force is sin(alpha) shaped; it needs no air angles.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "aero/aero_model.hpp"

namespace apflight::aero {

struct PhiTheoryParams {
  Eigen::Matrix3d phi_n_s2_per_m2 = Eigen::Matrix3d::Zero();  // row-major in the file
};

class PhiTheoryModel final : public AeroModel {
 public:
  // nullptr and *error set when a coefficient is not finite.
  static std::unique_ptr<PhiTheoryModel> create(const PhiTheoryParams& params, std::string* error);

  AeroWrench wrench(const Eigen::Vector3d& v_air_b_mps) const override;
  const char* name() const override { return "phi_theory"; }
  const PhiTheoryParams& params() const { return params_; }

 private:
  explicit PhiTheoryModel(const PhiTheoryParams& params) : params_(params) {}
  PhiTheoryParams params_;
};

}  // namespace apflight::aero
