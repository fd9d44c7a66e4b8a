// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// GNSS receiver model: position and velocity in the local NED frame (origin = home) with white
// noise, a fixed output rate and a latency: the sample published at t describes the vehicle at
// t - latency (time_of_validity_us). Outage (fault injection) publishes fix_type kNoFix.
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>

#include "sensors/gaussian_rng.hpp"
#include "sensors/sample_clock.hpp"
#include "sensors/sensor_noise.hpp"
#include "sensors/vehicle_truth.hpp"

namespace apflight::sitl::sensors {

// Numbering as in MAVLink GPS_FIX_TYPE.
enum class GnssFixType : std::uint8_t {
  kNoFix = 1,
  k2D = 2,
  k3D = 3,
  kDgps = 4,
  kRtkFloat = 5,
  kRtkFixed = 6
};

struct GnssParams {
  double rate_hz = 10.0;
  double latency_s = 0.1;                         // >= 0, rounded to microseconds
  GnssFixType fix_type = GnssFixType::kRtkFixed;  // reported while not in outage
  std::uint8_t satellites_used = 24;
  GnssNoise noise;
  std::uint64_t seed = 2;
};

const char* gnss_params_error(const GnssParams& params);

struct GnssSample {
  std::uint64_t timestamp_us = 0;                            // publication time
  std::uint64_t time_of_validity_us = 0;                     // the instant the solution describes
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();  // zero without a fix
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  GnssFixType fix_type = GnssFixType::kNoFix;
  std::uint8_t satellites_used = 0;
  // Receiver-reported 1-sigma accuracies (the noise parameters; large without a fix).
  double horizontal_accuracy_m = 0.0;
  double vertical_accuracy_m = 0.0;
  double speed_accuracy_mps = 0.0;
};

class Gnss {
 public:
  static constexpr int kMaxPending = 64;  // solutions in flight: latency * rate must stay below

  explicit Gnss(const GnssParams& params);  // invalid params -> defaults (check gnss_params_error)

  // Call at the physics rate with the current truth: takes a solution on the rate grid and
  // returns the one whose latency has elapsed, if any.
  std::optional<GnssSample> update(const VehicleTruth& truth);

  void set_outage(bool outage) { outage_ = outage; }
  // RTK float (fault injection): position noise and reported accuracy at least std_m, fix
  // type kRtkFloat, while std_m > 0.
  void set_degraded_position_std(double std_m) { degraded_std_m_ = std_m; }
  bool outage() const { return outage_; }
  const GnssParams& params() const { return params_; }

 private:
  GnssParams params_;
  GaussianRng rng_;
  SampleClock clock_;
  std::uint64_t latency_us_;
  std::array<GnssSample, kMaxPending> pending_{};
  int head_ = 0;
  int count_ = 0;
  bool outage_ = false;
  double degraded_std_m_ = 0.0;
};

}  // namespace apflight::sitl::sensors
