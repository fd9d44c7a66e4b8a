// SPDX-License-Identifier: BSD-3-Clause
#include "mpc/trajectory_reference.hpp"

#include <algorithm>

namespace apflight::mpc {

StageReference sample_stage_reference(const trajectory::PolyTrajectory& traj, double t_s,
                                      const flatness::FlatnessConfig& flat_cfg,
                                      const Eigen::Vector3d& wind_ned_mps) {
  const double duration_s = traj.total_duration_s();
  const trajectory::TrajectorySample smp = traj.sample(std::clamp(t_s, 0.0, duration_s));
  StageReference r;
  r.position_m = smp.position_m;
  r.velocity_mps = t_s > duration_s ? Eigen::Vector3d::Zero() : smp.velocity_mps;
  r.acceleration_mps2 = smp.acceleration_mps2;
  const flatness::FlatState<double> f =
      flatness::forward<double>(Eigen::Vector3d(smp.velocity_mps - wind_ned_mps),
                                smp.acceleration_mps2, smp.jerk_mps3, flat_cfg);
  r.yb_valid = f.finite;
  if (f.finite) r.yb = f.R_b.col(1);
  r.alpha_rad = f.alpha_rad;
  return r;
}

}  // namespace apflight::mpc
