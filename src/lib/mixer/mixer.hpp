// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Control allocation for the quadrotor tail-sitter: body wrench demand -> four motor thrusts.
//
// Effectiveness model (paper eq. thrust-model), w = B f with w = [F; Mx; My; Mz] in frame B:
//   F  = f1 + f2 + f3 + f4                         (thrust along x_b)
//   Mx = c_M * (s1 f1 + s2 f2 + s3 f3 + s4 f4)     (propeller drag torque, s_i = spin sign)
//   My = d_z * (f1 - f2 + f3 - f4)                 (motors 1, 3 at z = +d_z)
//   Mz = d_y * (-f1 - f2 + f3 + f4)                (motors 1, 2 at y = +d_y)
// The paper prints the Mx row as c_M [1, 1, -1, -1], which is -c_M/d_y times the Mz row: that
// matrix is singular (no independent control about x_b). Real quadrotors spin diagonal motor
// pairs the same way, so the default spin signs are [+1, -1, -1, +1] (a parameter).
//
// Axis naming for a tail-sitter (x_b = thrust axis, up in hover, nose in level flight):
//   x_b  "spin" axis:  hover yaw   / level-flight roll;  actuated only by prop torque (c_M),
//                      by far the weakest axis (c_M = 0.016 m against lever arms of 0.1-0.23 m).
//   y_b  "pitch":      pitch in hover and in level flight (top/bottom motor pairs, d_z).
//   z_b  "tilt-2":     hover roll  / level-flight yaw (left/right wing motors, d_y).
// y_b and z_b together steer the thrust axis, so they are the "tilt" axes.
//
// Desaturation: a lexicographic (strict-priority) allocation, tilt moments (My, Mz) first, then
// collective thrust F, then Mx. Lower-priority axes may only give (a demand is scaled toward
// zero, never inflated or reversed), the tilt pair is scaled jointly so the direction of the
// tilt moment is kept:
//   1. k   = largest tilt fraction in [0, 1] for which some collective and some Mx fraction in
//            [0, 1] keep every motor in range;
//   2. F   = the achievable collective closest to the demand, given k (Mx fraction still free);
//   3. lam = largest Mx fraction in [0, 1] that fits, given k and F.
// Each stage is a 2-variable linear programme solved exactly by enumerating the vertices of its
// (at most 16-sided) feasible polygon, so any demand that is feasible as a whole is reproduced
// exactly. A demand that fits as a whole takes a direct path (B^-1 w); a saturated one costs
// about 200 small 2x2 solves. Allocation-free, no exceptions.
#include <Eigen/Core>
#include <array>

namespace apflight::mixer {

inline constexpr int kNumMotors = 4;
using Wrench = Eigen::Vector4d;  // [F (N); Mx; My; Mz (N m)] in frame B
using MotorThrusts = Eigen::Vector4d;

enum WrenchAxis : int { kThrust = 0, kMomentX = 1, kMomentY = 2, kMomentZ = 3 };

struct MixerConfig {
  double d_y_m = 0.23;   // lateral motor offset (along y_b)
  double d_z_m = 0.10;   // vertical motor offset (along z_b)
  double c_m_m = 0.016;  // propeller torque / thrust ratio
  std::array<double, kNumMotors> spin_sign{+1.0, -1.0, -1.0, +1.0};  // sign of Mx per motor
  double max_thrust_n = 12.0;                                        // per motor
  double min_thrust_n = 0.0;  // per motor, >= 0 (idle thrust when armed)
};

// Per-axis saturation report: `upper` means the axis got less than demanded (the demand was
// above what could be delivered), `lower` the opposite. An integrator feeding this axis should
// not integrate further in a saturated direction.
struct SaturationFlags {
  std::array<bool, 4> upper{};  // indexed by WrenchAxis
  std::array<bool, 4> lower{};
  bool any() const {
    for (int i = 0; i < 4; ++i)
      if (upper[i] || lower[i]) return true;
    return false;
  }
};

struct MixerOutput {
  MotorThrusts thrust_n = MotorThrusts::Zero();  // always finite, in [min, max]
  Wrench achieved = Wrench::Zero();              // B * thrust_n
  SaturationFlags saturation{};
  bool input_invalid = false;  // a demand component was NaN/inf (replaced by 0)
};

class Mixer {
 public:
  // Set-up: validates the geometry (positive offsets, invertible B, 0 <= min < max).
  // Returns false (and keeps the previous/default geometry) on an invalid configuration.
  bool configure(const MixerConfig& config);
  Mixer() { configure(MixerConfig{}); }

  MixerOutput mix(const Wrench& demand) const;

  const Eigen::Matrix4d& effectiveness() const { return effectiveness_; }
  const Eigen::Matrix4d& allocation() const { return allocation_; }  // B^-1
  const MixerConfig& config() const { return config_; }

 private:
  MixerConfig config_{};
  Eigen::Matrix4d effectiveness_ = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d allocation_ = Eigen::Matrix4d::Zero();
};

// The effectiveness matrix B of the model above for a given configuration.
Eigen::Matrix4d effectiveness_matrix(const MixerConfig& config);

}  // namespace apflight::mixer
