// SPDX-License-Identifier: BSD-3-Clause
// Records realistic MPC QPs (qp/ocp_qp_io.hpp format) for the QP solver's tests and benchmarks:
// the aggressive transition of the MPC benchmark (hover -> 12 m/s in 2 s, flat-plate c_z(alpha)
// plant), one QP at hover and one mid-transition with a gust-like disturbance (active bounds).
// The QPs along the 12 m/s circle come from BM_MpcStep (APFLIGHT_RECORD_QP_DIR=DIR).
// Usage: mpc_record_qps <output directory>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "mpc/tailsitter_mpc.hpp"
#include "mpc/test/transition_scenario.hpp"

using namespace apflight::mpc;

namespace {

constexpr double kFlatPlateCz = -0.0941;

double plant_cz(const StateVec& x) {
  const Eigen::Vector3d vb = attitude(x).conjugate() * x.segment<3>(sidx::kVel);
  if (vb.norm() < 0.5) return kFlatPlateCz;
  return kFlatPlateCz * std::sin(std::atan2(vb.z(), vb.x()));
}

bool write(const TailsitterMpc& mpc, const std::string& path) {
  std::ofstream os(path);
  mpc.write_last_qp(os);
  if (!os) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output directory>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  scenario::Acceleration sc;
  sc.duration_s = 2.0;
  sc.cruise_mps = 12.0;
  MpcModelParams plant_params;
  plant_params.cz_alpha_gain_per_m_rad = 0.0;
  const TailsitterModel plant(plant_params);
  auto mpc = std::make_unique<TailsitterMpc>(MpcParams{});
  StateVec x = scenario::hover_state(plant_params, sc.altitude_m, kFlatPlateCz);
  mpc->initialize(scenario::measure(x), x.segment<4>(sidx::kThrust));
  const double dt = mpc->stage_dt_s();
  bool wrote_transition = false;
  MpcOutput out;
  for (int i = 0; i < 140; ++i) {
    const double t = i * dt;
    scenario::set_references(sc, t, mpc.get());
    const double speed = x.segment<3>(sidx::kVel).norm();
    if (!wrote_transition && speed >= 9.0) {
      // a copy of the controller takes the disturbed measurement; the loop goes on undisturbed
      auto probe = std::make_unique<TailsitterMpc>(*mpc);
      MpcState m = scenario::measure(x);
      m.body_rate_radps += Eigen::Vector3d(0.0, 1.2, 0.6);
      m.velocity_mps += Eigen::Vector3d(0.0, 2.0, 0.0);
      if (!usable(probe->feedback(m, &out)) || !write(*probe, dir + "/mpc_transition_gust.qp")) {
        return 1;
      }
      wrote_transition = true;
    }
    if (!usable(mpc->feedback(scenario::measure(x), &out))) {
      std::fprintf(stderr, "MPC failed at t = %.2f: %s\n", t, to_string(out.status));
      return 1;
    }
    if (i == 4 && !write(*mpc, dir + "/mpc_hover_start.qp")) return 1;
    for (int j = 0; j < 10; ++j) {
      x(sidx::kCz) = plant_cz(x);
      x = plant.step(x, out.thrust_rate_nps, dt / 10, 1);
    }
  }
  return 0;
}
