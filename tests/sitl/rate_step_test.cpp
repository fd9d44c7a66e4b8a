// SPDX-License-Identifier: BSD-3-Clause
// The 400 Hz inner loop on the real plant: hovering with rates held at zero, a 0.5 rad/s
// body-rate step on each axis settles within 0.3 s with less than 20 % overshoot, on each
// airframe. In-process lockstep: the SITL vehicle (CVODE plant, sensors, DShot decoding) and
// the firmware's estimator (ground-truth mode: this tests the rate loop, not the EKF),
// rate_control and dshot_output modules; the test stands in for the commander and the MPC by
// publishing commander_status and mpc_command. Each TEST runs in its own process (ctest), since
// modules are process-wide singletons.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "constants/constants.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "vehicle/sitl_vehicle.hpp"
#include "work_queue/work_queue.hpp"

using namespace apflight;

namespace {

struct StepResult {
  double overshoot = 1e9;  // (peak - step) / step
  double settle_s = 1e9;   // last time outside +-10 % of the step, after the step
  double final_rate = 0.0;
};

// The commander and MPC stand-in: MPC control, a rate setpoint per axis, thrust acceleration g.
struct CommandSource final : wq::WorkItem {
  CommandSource() : WorkItem("test_cmd", wq::QueueId::kMpc) {}
  void Run() override {
    msg::CommanderStatus s{};
    s.timestamp = time::now_us();
    s.nav_state = msg::CommanderStatus::NAV_MISSION;
    s.control_source = msg::CommanderStatus::CONTROL_MPC;
    s.armed = true;
    status.publish(s);
    msg::MpcCommand c{};
    c.timestamp = s.timestamp;
    for (int i = 0; i < 3; ++i)
      c.angular_velocity_radps[i] = s.timestamp >= step_us && i == axis ? 0.5 : 0.0;
    c.thrust_acc_mps2 = kGravity_mps2;
    c.valid = true;
    cmd.publish(c);
  }
  int axis = 0;
  uint64_t step_us = 0;
  bus::Publication<msg::CommanderStatus> status{0};
  bus::Publication<msg::MpcCommand> cmd{0};
};

StepResult fly_step(const std::string& airframe, int axis) {
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  std::string err;
  EXPECT_TRUE(param::load_file(std::string(src) + "/boards/sitl/default.params.yaml", &err)) << err;
  param::set(param::Id::EST_SOURCE, 1.0);
  time::enable_lockstep(0);

  sitl::SitlVehicleConfig vc = sitl::SitlVehicleConfig::from_params();
  vc.airframe = airframe;
  vc.start_position_ned_m = Eigen::Vector3d(0.0, 0.0, -20.0);
  vc.start_motor_thrust_n = vc.plant.mass_kg * vc.plant.gravity_mps2 / 4.0;
  static sitl::SitlVehicle vehicle;
  EXPECT_TRUE(vehicle.init(vc, &err)) << err;

  module::StartContext ctx;
  ctx.lockstep = true;
  for (const char* name : {"estimator", "rate_control", "dshot_output"}) {
    module::Module* m = module::find(name);
    EXPECT_NE(m, nullptr) << name;
    if (m != nullptr) {
      EXPECT_TRUE(m->start(ctx)) << name;
    }
  }
  static CommandSource source;
  source.axis = axis;
  source.step_us = 1000000;          // 1 s of hover with zero rates first
  source.ScheduleOnInterval(20000);  // 50 Hz, as the MPC

  StepResult r;
  double peak = 0.0;
  double last_outside_s = 0.0;
  auto& mgr = wq::WorkQueueManager::instance();
  for (uint64_t t = 0; t <= source.step_us + 800000; t += vehicle.step_us()) {
    vehicle.publish_sensors(t);
    mgr.advance_to(t);
    vehicle.apply_actuators(t);
    EXPECT_TRUE(vehicle.step());
    const double w = vehicle.plant().state().body_rate_radps[axis];
    if (t < source.step_us) {
      EXPECT_LT(vehicle.plant().state().body_rate_radps.norm(), 0.05)
          << "rates not held at zero in hover";
      continue;
    }
    const double since = static_cast<double>(t - source.step_us) * 1e-6;
    peak = std::max(peak, w);
    if (std::fabs(w - 0.5) > 0.05) last_outside_s = since;
    r.final_rate = w;
  }
  r.overshoot = (peak - 0.5) / 0.5;
  r.settle_s = last_outside_s;
  return r;
}

void check(const std::string& airframe, int axis) {
  const StepResult r = fly_step(airframe, axis);
  EXPECT_LT(r.overshoot, 0.20) << airframe << " axis " << axis;
  EXPECT_LE(r.settle_s, 0.30) << airframe << " axis " << axis;
  EXPECT_NEAR(r.final_rate, 0.5, 0.05) << airframe << " axis " << axis;
  std::printf("rate step %s axis %d: overshoot %.1f %%, settled after %.3f s\n", airframe.c_str(),
              axis, 100.0 * r.overshoot, r.settle_s);
}

}  // namespace

TEST(RateStep, LyuGlobalX) {
  check("lyu_global", 0);
}
TEST(RateStep, LyuGlobalY) {
  check("lyu_global", 1);
}
TEST(RateStep, LyuGlobalZ) {
  check("lyu_global", 2);
}
TEST(RateStep, MaBsplineX) {
  check("ma_bspline", 0);
}
TEST(RateStep, MaBsplineY) {
  check("ma_bspline", 1);
}
TEST(RateStep, MaBsplineZ) {
  check("ma_bspline", 2);
}
TEST(RateStep, PhiTheoryX) {
  check("phi_theory", 0);
}
TEST(RateStep, PhiTheoryY) {
  check("phi_theory", 1);
}
TEST(RateStep, PhiTheoryZ) {
  check("phi_theory", 2);
}
