// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_actuators.hpp"

#include <cmath>

namespace apflight::hitl {

namespace {
constexpr float kDshotValueMax = 2047.0f;
}

mavlink::HilActuatorControls encode_actuators(const std::array<uint16_t, kNumMotors>& dshot_values,
                                              bool armed, uint64_t sample_time_us) {
  mavlink::HilActuatorControls m{};
  m.time_usec = sample_time_us;
  for (int i = 0; i < kNumMotors; ++i) m.controls[i] = static_cast<float>(dshot_values[i]);
  m.mode = armed ? mavlink::kModeFlagSafetyArmed : 0;
  return m;
}

DecodedActuators decode_actuators(const mavlink::HilActuatorControls& m) {
  DecodedActuators d;
  for (int i = 0; i < kNumMotors; ++i) {
    const float c = m.controls[i];
    // A value the ESCs cannot receive is refused whole: the simulator keeps the last command.
    if (!std::isfinite(c) || c < 0.0f || c > kDshotValueMax || c != std::floor(c)) return d;
    d.dshot_values[i] = static_cast<uint16_t>(c);
  }
  d.armed = (m.mode & mavlink::kModeFlagSafetyArmed) != 0;
  d.sample_time_us = m.time_usec;
  d.ok = true;
  return d;
}

}  // namespace apflight::hitl
