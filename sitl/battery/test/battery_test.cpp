// SPDX-License-Identifier: BSD-3-Clause
#include "battery/battery.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace apflight::sitl::battery;

TEST(Battery, CellCurveRunsFromEmptyToFullAndClamps) {
  EXPECT_DOUBLE_EQ(cell_open_circuit_v(1.0), 4.20);
  EXPECT_DOUBLE_EQ(cell_open_circuit_v(0.0), 3.30);
  EXPECT_DOUBLE_EQ(cell_open_circuit_v(0.5), 3.80);
  EXPECT_NEAR(cell_open_circuit_v(0.95), 4.13, 1e-12);  // between the 0.9 and 1.0 points
  EXPECT_DOUBLE_EQ(cell_open_circuit_v(2.0), 4.20);
  EXPECT_DOUBLE_EQ(cell_open_circuit_v(-1.0), 3.30);
  EXPECT_DOUBLE_EQ(cell_open_circuit_v(std::nan("")), 3.30);
  for (double s = 0.0; s < 1.0; s += 0.01)
    EXPECT_LT(cell_open_circuit_v(s), cell_open_circuit_v(s + 0.01));
}

// Momentum theory: P = T^1.5 / sqrt(2 rho A) / efficiency.
TEST(Battery, RotorPowerFollowsMomentumTheory) {
  RotorPowerParams p;
  const double area = M_PI * 0.25 * 0.254 * 0.254;
  EXPECT_NEAR(rotor_power_w(5.0, p), std::pow(5.0, 1.5) / std::sqrt(2.0 * 1.225 * area) / 0.5,
              1e-9);
  EXPECT_NEAR(rotor_power_w(20.0, p) / rotor_power_w(5.0, p), 8.0, 1e-9);  // 4^1.5
  EXPECT_EQ(rotor_power_w(0.0, p), 0.0);
  EXPECT_EQ(rotor_power_w(-3.0, p), 0.0);
  EXPECT_EQ(rotor_power_w(std::numeric_limits<double>::infinity(), p), 0.0);
}

TEST(Battery, PackDeliversThePowerAskedAndDrainsItsCapacity) {
  PackParams pp;
  pp.avionics_w = 0.0;
  Pack pack(pp);
  EXPECT_DOUBLE_EQ(pack.voltage_v(), 16.8);  // 4 cells, full, at rest
  pack.draw(300.0, 0.0);
  // P = V I at the terminals, and V = V_oc - R I.
  EXPECT_NEAR(pack.voltage_v() * pack.current_a(), 300.0, 1e-9);
  EXPECT_NEAR(pack.voltage_v(), 16.8 - 0.025 * pack.current_a(), 1e-12);
  EXPECT_FALSE(pack.power_limited());
  // 10 A for 15 min is 2500 mAh: half the pack.
  Pack constant(pp);
  double t = 0.0;
  for (; t < 900.0; t += 0.01) constant.draw(10.0 * constant.voltage_v(), 0.01);
  EXPECT_NEAR(constant.discharged_mah(), 2500.0, 15.0);
  EXPECT_NEAR(constant.state_of_charge(), 0.5, 0.005);
  EXPECT_LT(constant.voltage_v(), 4 * 3.80);  // under load, below the half-charge rest voltage
}

TEST(Battery, OverloadAndBadInputStayFinite) {
  PackParams pp;
  Pack pack(pp);
  pack.draw(1e6, 0.01);  // far beyond V_oc^2 / 4R = 2822 W
  EXPECT_TRUE(pack.power_limited());
  EXPECT_NEAR(pack.voltage_v(), 8.4, 1e-9);  // the maximum-power point: half the rest voltage
  pack.draw(std::nan(""), 0.01);
  EXPECT_FALSE(pack.power_limited());
  EXPECT_NEAR(pack.current_a() * pack.voltage_v(), pp.avionics_w, 1e-9);  // only the avionics
  const double soc = pack.state_of_charge();
  pack.draw(100.0, -1.0);
  pack.draw(100.0, std::nan(""));
  EXPECT_DOUBLE_EQ(pack.state_of_charge(), soc);            // no time: nothing drawn
  for (int i = 0; i < 100000; ++i) pack.draw(2000.0, 1.0);  // far past empty
  EXPECT_EQ(pack.state_of_charge(), 0.0);
  EXPECT_TRUE(std::isfinite(pack.voltage_v()));
  EXPECT_NE(pack_params_error(PackParams{0, 5000.0, 0.02, 10.0}), nullptr);
  EXPECT_NE(pack_params_error(PackParams{4, 0.0, 0.02, 10.0}), nullptr);
  EXPECT_NE(pack_params_error(PackParams{4, 5000.0, 0.0, 10.0}), nullptr);
  EXPECT_NE(pack_params_error(PackParams{4, 5000.0, 0.02, std::nan("")}), nullptr);
  EXPECT_EQ(pack_params_error(PackParams{}), nullptr);
}
