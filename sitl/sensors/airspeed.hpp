// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Pitot-static airspeed sensor (MS4525DO class) along the thrust axis x_b: differential pressure
// dp = 0.5 rho v_x |v_x| of the air velocity's x_b component, through a first-order lag (the
// tubing), plus a constant offset and white noise; the indicated airspeed is
// sign(dp) sqrt(2 |dp| / rho). Faults: stuck (the last reading is held), blocked (the total
// port sees static pressure: dp is the offset and the noise only), non-finite output.
// Off by default: most tail-sitters carry none. Deterministic for a seed.
#include <cstdint>
#include <optional>

#include "sensors/gaussian_rng.hpp"
#include "sensors/sample_clock.hpp"

namespace apflight::sitl::sensors {

struct AirspeedParams {
  double rate_hz = 50.0;
  double air_density_kgpm3 = 1.225;   // the sensor's conversion and the truth (low altitude)
  double noise_pa = 1.5;              // white, 1-sigma
  double offset_pa = 1.0;             // zero offset left after calibration
  double lag_time_constant_s = 0.02;  // pneumatic lag of the tubing
  std::uint64_t seed = 6;
};

const char* airspeed_params_error(const AirspeedParams& params);

enum class AirspeedFault : std::uint8_t { kNone, kStuck, kBlocked, kNotFinite };

struct AirspeedSample {
  std::uint64_t timestamp_us = 0;
  double differential_pressure_pa = 0.0;
  double indicated_airspeed_mps = 0.0;  // along x_b, negative for reverse flow
};

class AirspeedSensor {
 public:
  explicit AirspeedSensor(const AirspeedParams& params);  // invalid params -> defaults

  // air_speed_x_mps: the air velocity's component along x_b (v_B,x of v_B = R^T (v - w)).
  std::optional<AirspeedSample> update(std::uint64_t time_us, double air_speed_x_mps,
                                       AirspeedFault fault);

 private:
  AirspeedParams params_;
  GaussianRng rng_;
  SampleClock clock_;
  double lagged_pa_ = 0.0;
  std::uint64_t last_us_ = 0;
  bool has_last_ = false;
  AirspeedSample last_sample_;
};

}  // namespace apflight::sitl::sensors
