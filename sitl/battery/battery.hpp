// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The simulated flight battery: a lithium-polymer pack (open-circuit voltage from the state of
// charge along a typical LiPo cell's discharge curve, one internal resistance) delivering the
// electrical power the rotors and the avionics ask for, and the rotors' electrical power from
// their thrust (momentum theory: ideal induced power over a figure of merit and the motor and
// ESC efficiency, lumped in one efficiency). Pure: no topics, no heap.
namespace apflight::sitl::battery {

struct PackParams {
  int cells = 4;  // in series
  double capacity_mah = 5000.0;
  double internal_resistance_ohm = 0.025;  // of the whole pack
  double avionics_w = 15.0;                // companion computer, radio, sensors
};
// nullptr if usable, else what is wrong.
const char* pack_params_error(const PackParams& p);

struct RotorPowerParams {
  double rotor_diameter_m = 0.254;  // 10 inch propellers
  double air_density_kgpm3 = 1.225;
  double efficiency = 0.5;  // figure of merit x motor and ESC efficiency
};

// One cell's open-circuit voltage at a state of charge 0 .. 1 (clamped) [V].
double cell_open_circuit_v(double state_of_charge);
// Electrical power of one rotor producing thrust_n (negative or non-finite: 0) [W].
double rotor_power_w(double thrust_n, const RotorPowerParams& p);

class Pack {
 public:
  explicit Pack(const PackParams& p) : p_(p), voltage_v_(open_circuit_v()) {}
  // Delivers power_w (the loads; the avionics are added) for dt_s: the current I with
  // power = (V_oc - R I) I. Beyond the most the pack can give (V_oc^2 / 4R) it gives that (the
  // voltage sags to half). Non-finite or negative input draws only the avionics.
  void draw(double power_w, double dt_s);
  // At the terminals during the last draw (at rest before the first) [V].
  double voltage_v() const { return voltage_v_; }
  double current_a() const { return current_a_; }
  double state_of_charge() const { return soc_; }
  double discharged_mah() const { return discharged_mah_; }
  bool power_limited() const { return power_limited_; }
  const PackParams& params() const { return p_; }

 private:
  double open_circuit_v() const;
  PackParams p_;
  double soc_ = 1.0;
  double voltage_v_ = 0.0;
  double current_a_ = 0.0;
  double discharged_mah_ = 0.0;
  bool power_limited_ = false;
};

}  // namespace apflight::sitl::battery
