// SPDX-License-Identifier: BSD-3-Clause
#include "battery/battery.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::sitl::battery {

namespace {

// A LiPo cell at rest, state of charge 0, 0.1, .. 1.0 [V].
constexpr double kCellOcvV[] = {3.30, 3.60, 3.68, 3.73, 3.77, 3.80, 3.84, 3.89, 3.96, 4.06, 4.20};
constexpr int kCurvePoints = static_cast<int>(sizeof(kCellOcvV) / sizeof(kCellOcvV[0]));
constexpr double kPi = 3.14159265358979323846;

}  // namespace

const char* pack_params_error(const PackParams& p) {
  if (p.cells < 1 || p.cells > 14) return "cells must be 1 .. 14";
  if (!(p.capacity_mah > 0.0) || !std::isfinite(p.capacity_mah)) return "capacity must be > 0";
  if (!(p.internal_resistance_ohm > 0.0) || !std::isfinite(p.internal_resistance_ohm))
    return "internal resistance must be > 0";
  if (!(p.avionics_w >= 0.0) || !std::isfinite(p.avionics_w)) return "avionics power must be >= 0";
  return nullptr;
}

double cell_open_circuit_v(double state_of_charge) {
  const double s = std::isfinite(state_of_charge) ? std::clamp(state_of_charge, 0.0, 1.0) : 0.0;
  const double x = s * (kCurvePoints - 1);
  const int i = std::min(static_cast<int>(x), kCurvePoints - 2);
  return kCellOcvV[i] + (x - i) * (kCellOcvV[i + 1] - kCellOcvV[i]);
}

double rotor_power_w(double thrust_n, const RotorPowerParams& p) {
  if (!std::isfinite(thrust_n) || thrust_n <= 0.0) return 0.0;
  const double disc_area_m2 = kPi * 0.25 * p.rotor_diameter_m * p.rotor_diameter_m;
  const double ideal_w =
      std::pow(thrust_n, 1.5) / std::sqrt(2.0 * p.air_density_kgpm3 * disc_area_m2);
  return ideal_w / p.efficiency;
}

double Pack::open_circuit_v() const {
  return p_.cells * cell_open_circuit_v(soc_);
}

void Pack::draw(double power_w, double dt_s) {
  const double loads_w = std::isfinite(power_w) && power_w > 0.0 ? power_w : 0.0;
  const double p = loads_w + p_.avionics_w;
  const double v_oc = open_circuit_v();
  const double r = p_.internal_resistance_ohm;
  const double disc = v_oc * v_oc - 4.0 * r * p;
  power_limited_ = disc < 0.0;
  // The smaller root: the operating point on the stable side of the maximum-power point.
  current_a_ = power_limited_ ? v_oc / (2.0 * r) : (v_oc - std::sqrt(disc)) / (2.0 * r);
  voltage_v_ = v_oc - r * current_a_;
  if (!std::isfinite(dt_s) || dt_s <= 0.0) return;
  const double drawn_mah = current_a_ * dt_s / 3.6;
  discharged_mah_ += drawn_mah;
  soc_ = std::max(0.0, soc_ - drawn_mah / p_.capacity_mah);
}

}  // namespace apflight::sitl::battery
