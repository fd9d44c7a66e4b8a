// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Barometer model: altitude above the NED origin (-z) with white noise and a random-walk drift,
// and the ISA static pressure of the measured altitude. Deterministic for a seed.
#include <cstdint>
#include <optional>

#include "sensors/gaussian_rng.hpp"
#include "sensors/sample_clock.hpp"
#include "sensors/sensor_noise.hpp"
#include "sensors/vehicle_truth.hpp"

namespace apflight::sitl::sensors {

struct BaroParams {
  double rate_hz = 50.0;
  double origin_pressure_pa = 101325.0;  // static pressure at z = 0
  double origin_temperature_k = 288.15;  // ISA temperature at z = 0
  BaroNoise noise;
  std::uint64_t seed = 3;
};

const char* baro_params_error(const BaroParams& params);

struct BaroSample {
  std::uint64_t timestamp_us = 0;
  double altitude_m = 0.0;   // above the origin, positive up (noise and drift included)
  double pressure_pa = 0.0;  // ISA pressure at that altitude
};

// ISA troposphere: p = p0 (1 - L h / T0)^(g M / (R L)).
double isa_pressure_pa(double altitude_m, double origin_pressure_pa, double origin_temperature_k);

class Barometer {
 public:
  explicit Barometer(const BaroParams& params);  // invalid params -> defaults

  std::optional<BaroSample> update(const VehicleTruth& truth);
  BaroSample measure(std::uint64_t time_us, double true_altitude_m);
  double drift_m() const { return drift_m_; }
  // A step in the reading (fault injection: a pressure step, a knocked static port); the
  // pressure is that of the offset altitude, so both fields agree.
  void set_offset_m(double offset_m) { offset_m_ = offset_m; }

 private:
  BaroParams params_;
  GaussianRng rng_;
  SampleClock clock_;
  double drift_m_ = 0.0;
  double offset_m_ = 0.0;
  std::uint64_t last_us_ = 0;
  bool has_last_ = false;
};

}  // namespace apflight::sitl::sensors
