// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Output stage: per-motor thrust demand (N) -> throttle (inverse static thrust curve) -> DShot
// value -> frame. The last line of defence before the ESCs:
//   * disarmed: value 0 (motor stop) regardless of the demand;
//   * armed: a non-finite demand gives the idle throttle, a demand outside [0, max thrust] is
//     clamped; both are counted (cumulative counters in the output) and flagged per motor;
//   * armed never goes below the idle throttle, so a spinning motor is not stopped in flight.
#include <array>
#include <cstdint>

#include "motor/motor_curve.hpp"

namespace apflight::dshot {

inline constexpr int kNumMotors = 4;

struct MotorOutputConfig {
  motor::MotorCurve curve{};       // firmware's copy of the thrust curve (max_thrust_n, k)
  double idle_throttle = 0.05;     // armed minimum, 0..1
  bool request_telemetry = false;  // telemetry bit in every frame
};

struct MotorOutputReport {
  std::array<std::uint16_t, kNumMotors> frames{};  // 16-bit DShot words to send
  std::array<std::uint16_t, kNumMotors> values{};  // 11-bit values inside them
  std::array<double, kNumMotors> throttle{};       // 0..1 actually commanded
  std::array<bool, kNumMotors> sanitised{};        // this cycle's demand was NaN/inf/out of range
  std::uint32_t nonfinite_count = 0;               // cumulative, since configure()
  std::uint32_t out_of_range_count = 0;            // cumulative
  bool armed = false;
};

class MotorOutput {
 public:
  MotorOutput() { configure(MotorOutputConfig{}); }
  // False (configuration unchanged) for a non-positive or non-finite max thrust, a curve
  // share outside [0, 1] or an idle throttle outside [0, 0.3].
  bool configure(const MotorOutputConfig& config);
  MotorOutputReport update(const std::array<double, kNumMotors>& thrust_n, bool armed);
  const MotorOutputConfig& config() const { return config_; }

 private:
  MotorOutputConfig config_{};
  std::uint32_t nonfinite_count_ = 0;
  std::uint32_t out_of_range_count_ = 0;
};

}  // namespace apflight::dshot
