// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Small aerodynamic models for the plant's tests and benchmark (the airframe models proper live
// in src/lib/aero). PhiTestAero: the phi-theory force of ../shared/aero/phi_theory.yaml plus a
// statically stable pitching moment and rate-free yaw/roll moments from sideslip.
#include <cmath>
#include <limits>

#include "aero/aero_model.hpp"

namespace apflight::sitl::test {

class ZeroAero final : public aero::AeroModel {
 public:
  aero::AeroWrench wrench(const Eigen::Vector3d&) const override { return {}; }
  const char* name() const override { return "zero"; }
};

class PhiTestAero final : public aero::AeroModel {
 public:
  aero::AeroWrench wrench(const Eigen::Vector3d& v) const override {
    const double speed = v.norm();
    aero::AeroWrench w;
    w.force_b_n = Eigen::Vector3d(kPhiX * v.x(), 0.0, kPhiZ * v.z()) * speed;
    // Positive alpha (v_z > 0) pitches the nose down; sideslip (v_y) gives roll and yaw.
    w.moment_b_nm = Eigen::Vector3d(kRoll * v.y(), kPitch * v.z(), kYaw * v.y()) * speed;
    return w;
  }
  const char* name() const override { return "phi_test"; }

  static constexpr double kPhiX = -0.028810194682436067;  // N s^2/m^2
  static constexpr double kPhiZ = -0.28810194682436063;
  static constexpr double kPitch = -0.004;  // N m s^2/m^2
  static constexpr double kRoll = -0.001;
  static constexpr double kYaw = 0.002;
};

// Returns NaN above an airspeed: a broken model, to test the plant's failure handling.
class NanAboveSpeedAero final : public aero::AeroModel {
 public:
  explicit NanAboveSpeedAero(double speed_mps) : speed_mps_(speed_mps) {}
  aero::AeroWrench wrench(const Eigen::Vector3d& v) const override {
    aero::AeroWrench w;
    if (v.norm() > speed_mps_) w.force_b_n.x() = std::numeric_limits<double>::quiet_NaN();
    return w;
  }
  const char* name() const override { return "nan_above_speed"; }

 private:
  double speed_mps_;
};

// PhiTestAero that returns NaN for its next `count` evaluations after fail_next(count): a
// transient fault, to test the plant's retry after a CVODE failure.
class TransientNanAero final : public aero::AeroModel {
 public:
  void fail_next(int count) { failures_left_ = count; }
  aero::AeroWrench wrench(const Eigen::Vector3d& v) const override {
    aero::AeroWrench w = phi_.wrench(v);
    if (failures_left_ > 0) {
      --failures_left_;
      w.force_b_n.x() = std::numeric_limits<double>::quiet_NaN();
    }
    return w;
  }
  const char* name() const override { return "transient_nan"; }

 private:
  PhiTestAero phi_;
  mutable int failures_left_ = 0;
};

}  // namespace apflight::sitl::test
