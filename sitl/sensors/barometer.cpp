// SPDX-License-Identifier: BSD-3-Clause
#include "sensors/barometer.hpp"

#include <algorithm>
#include <cmath>

#include "constants/constants.hpp"
#include "validation/checks.hpp"

namespace apflight::sitl::sensors {

namespace {
using validation::non_negative;
using validation::positive;
constexpr double kLapseRateKPerM = 0.0065;
constexpr double kIsaExponent =
    kGravity_mps2 * 0.0289644 / (8.3144598 * kLapseRateKPerM);  // 5.2559
}  // namespace

const char* baro_params_error(const BaroParams& p) {
  if (!positive(p.rate_hz) || p.rate_hz > 1e6) return "baro rate_hz must be in (0, 1e6]";
  if (!positive(p.origin_pressure_pa) || !positive(p.origin_temperature_k)) {
    return "baro origin pressure and temperature must be > 0";
  }
  if (!non_negative(p.noise.height_sigma_m) || !non_negative(p.noise.drift_random_walk_m_per_rts)) {
    return "baro noise parameters must be finite and >= 0";
  }
  return nullptr;
}

double isa_pressure_pa(double altitude_m, double p0, double t0) {
  // Clamped to the troposphere model's domain (and away from a non-positive base).
  const double ratio = std::max(1.0 - kLapseRateKPerM * altitude_m / t0, 0.05);
  return p0 * std::pow(ratio, kIsaExponent);
}

Barometer::Barometer(const BaroParams& params)
    : params_(baro_params_error(params) == nullptr ? params : BaroParams{}),
      rng_(params_.seed),
      clock_(params_.rate_hz) {}

std::optional<BaroSample> Barometer::update(const VehicleTruth& truth) {
  if (!clock_.due(truth.time_us)) return std::nullopt;
  return measure(truth.time_us, -truth.position_ned_m.z());
}

BaroSample Barometer::measure(std::uint64_t time_us, double true_altitude_m) {
  if (has_last_ && time_us > last_us_) {
    drift_m_ += rng_.normal(params_.noise.drift_random_walk_m_per_rts *
                            std::sqrt(1e-6 * static_cast<double>(time_us - last_us_)));
  }
  last_us_ = time_us;
  has_last_ = true;
  BaroSample s;
  s.timestamp_us = time_us;
  const double h = std::isfinite(true_altitude_m) ? true_altitude_m : 0.0;
  s.altitude_m = h + drift_m_ + offset_m_ + rng_.normal(params_.noise.height_sigma_m);
  s.pressure_pa =
      isa_pressure_pa(s.altitude_m, params_.origin_pressure_pa, params_.origin_temperature_k);
  return s;
}

}  // namespace apflight::sitl::sensors
