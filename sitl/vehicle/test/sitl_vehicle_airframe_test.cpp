// SPDX-License-Identifier: BSD-3-Clause
// The simulated vehicle from an airframe file: the file's vehicle section is the plant's
// truth (a heavier vehicle falls at the thrust that holds the default one), and a vehicle whose
// motors cannot lift it, from a file or from SIM_* values, is refused before anything flies.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "aero/airframe_loader.hpp"
#include "constants/constants.hpp"
#include "vehicle/sitl_vehicle.hpp"

namespace {

namespace fs = std::filesystem;
using apflight::sitl::SitlVehicle;
using apflight::sitl::SitlVehicleConfig;

// phi_theory's tables plus a vehicle section of this mass and motor thrust.
fs::path airframe_with_vehicle(const std::string& name, double mass_kg, double max_thrust_n) {
  std::ifstream in(apflight::aero::default_airframe_dir() / "phi_theory.yaml");
  std::stringstream text;
  text << in.rdbuf() << "vehicle:\n  mass_kg: " << mass_kg
       << "\n  inertia_kgm2: [0.02, 0.021, 0.023]\n  motor_arm_y_m: 0.23\n"
          "  motor_arm_z_m: 0.3\n  motor_torque_coefficient_m: 0.016\n"
          "  motor_max_thrust_n: "
       << max_thrust_n
       << "\n  motor_quadratic_k: 0.7\n  motor_time_constant_s: 0.076\n"
          "  wing_area_m2: 0.25\n  wing_span_m: 1.1\n";
  const fs::path path = fs::temp_directory_path() / ("apflight_vehicle_" + name + ".yaml");
  std::ofstream(path) << text.str();
  return path;
}

// Airborne, motors at the default vehicle's hover thrust (2 kg x g / 4), held for 40 ms (the
// DShot timeout is 50 ms): the vertical speed reached.
double vertical_speed_after_40ms(const SitlVehicleConfig& base, const fs::path& file) {
  SitlVehicleConfig cfg = base;
  cfg.airframe_file = file.string();
  cfg.start_position_ned_m = Eigen::Vector3d(0.0, 0.0, -20.0);
  cfg.start_motor_thrust_n = 2.0 * apflight::kGravity_mps2 / 4.0;
  SitlVehicle vehicle;
  std::string error;
  EXPECT_TRUE(vehicle.init(cfg, &error)) << error;
  for (uint64_t t = 0; t < 40000; t += vehicle.step_us()) {
    vehicle.apply_actuators(t);
    EXPECT_TRUE(vehicle.step());
  }
  return vehicle.plant().state().velocity_ned_mps.z();
}

TEST(SitlVehicleAirframe, TheFilesVehicleIsThePlantsTruth) {
  SitlVehicleConfig cfg;
  cfg.noise = apflight::sitl::sensors::SensorNoise::ideal();
  const fs::path light = airframe_with_vehicle("light", 2.0, 12.0);
  const fs::path heavy = airframe_with_vehicle("heavy", 3.0, 12.0);
  SitlVehicle vehicle;
  std::string error;
  cfg.airframe_file = heavy.string();
  ASSERT_TRUE(vehicle.init(cfg, &error)) << error;
  EXPECT_DOUBLE_EQ(vehicle.plant().params().mass_kg, 3.0);
  EXPECT_DOUBLE_EQ(vehicle.plant().params().inertia_kgm2(2, 2), 0.023);
  // Thrust for 2 kg: the 2 kg vehicle holds, the 3 kg one falls at g / 3.
  EXPECT_NEAR(vertical_speed_after_40ms(cfg, light), 0.0, 0.005);
  EXPECT_NEAR(vertical_speed_after_40ms(cfg, heavy), apflight::kGravity_mps2 / 3.0 * 0.04, 0.01);
  fs::remove(light);
  fs::remove(heavy);
}

TEST(SitlVehicleAirframe, MotorsThatCannotLiftTheVehicleAreRefused) {
  SitlVehicleConfig cfg;
  const fs::path weak = airframe_with_vehicle("weak", 3.0, 7.0);  // 28 N < 29.4 N
  cfg.airframe_file = weak.string();
  SitlVehicle vehicle;
  std::string error;
  EXPECT_FALSE(vehicle.init(cfg, &error));
  EXPECT_NE(error.find(weak.string() + ":"), std::string::npos) << error;
  EXPECT_NE(error.find("cannot hover"), std::string::npos) << error;
  fs::remove(weak);
  // The named airframe with SIM_* values that cannot lift 2 kg.
  SitlVehicleConfig sim;
  sim.plant.motor_curve.max_thrust_n = 4.5;  // 18 N < 19.6 N
  EXPECT_FALSE(vehicle.init(sim, &error));
  EXPECT_NE(error.find("cannot hover"), std::string::npos) << error;
}

}  // namespace
