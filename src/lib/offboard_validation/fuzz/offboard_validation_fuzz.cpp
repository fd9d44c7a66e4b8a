// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: inbound DDS sample validation (what the bridge runs on every received command and
// trajectory before anything reaches the bus). The input's bytes become a command (code and
// four parameters), a trajectory message's fields (piece count, durations, coefficients, start
// point) and the vehicle position, exactly as a malicious or broken sample could carry them.
// Property: every verdict is a known reason with a text when rejected, and an accepted
// trajectory really is within the limits (count, durations, total, finite bounded coefficients).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "offboard_validation/offboard_validation.hpp"

namespace {

using namespace apflight::offboard_validation;

constexpr int kCapacity = 64;  // pieces a trajectory message holds
constexpr int kCoeffs = 8;     // 7th-order pieces

// Reads the next T from the input (zero once it is used up).
struct Reader {
  const uint8_t* data;
  std::size_t size;
  std::size_t pos = 0;
  template <class T>
  T next() {
    T v{};
    const std::size_t n = std::min(sizeof(T), size - std::min(pos, size));
    if (n > 0) std::memcpy(&v, data + pos, n);
    pos += sizeof(T);
    return v;
  }
};

void check_text(const Verdict& v) {
  if (static_cast<int>(v.reason) >= static_cast<int>(Reason::kCount)) std::abort();
  if (!v.ok() && v.text[0] == '\0') std::abort();  // a rejection must say why
  if (std::memchr(v.text, '\0', sizeof(v.text)) == nullptr) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  Reader in{data, size};

  static const CommandRule kRules[] = {{1, 0.0, 0.0}, {2, 0.0, 1.0}, {3, 0.0, 100.0}, {4, 0.0, 0.0},
                                       {5, 0.0, 0.0}, {6, 0.0, 0.0}, {7, 0.0, 0.0}};
  const uint16_t code = in.next<uint16_t>();
  double param[4];
  for (double& p : param) p = in.next<double>();
  check_text(check_command(code, param, kRules, 7));

  static double duration_s[kCapacity];
  static double coefficients[kCapacity * kCoeffs * 3];
  double start[3];
  const auto piece_count = static_cast<long>(in.next<int32_t>());
  for (double& s : start) s = in.next<double>();
  VehiclePosition vehicle;
  vehicle.valid = (in.next<uint8_t>() & 1) != 0;
  for (double& p : vehicle.position_m) p = in.next<double>();
  for (double& d : duration_s) d = in.next<double>();
  for (double& c : coefficients) c = in.next<double>();
  const TrajectoryView view{piece_count, kCapacity, kCoeffs, duration_s, coefficients, start};
  const TrajectoryLimits limits;
  const Verdict v = check_trajectory(view, vehicle, limits);
  check_text(v);
  if (v.ok()) {
    if (piece_count < 1 || piece_count > kCapacity) std::abort();
    double total = 0.0;
    for (long i = 0; i < piece_count; ++i) {
      if (!(duration_s[i] >= limits.min_piece_s && duration_s[i] <= limits.max_piece_s))
        std::abort();
      total += duration_s[i];
      for (int k = 0; k < kCoeffs * 3; ++k) {
        const double c = coefficients[i * kCoeffs * 3 + k];
        if (!std::isfinite(c) || std::abs(c) > limits.max_abs_coefficient) std::abort();
      }
    }
    if (total > limits.max_total_s) std::abort();
    if (!vehicle.valid) std::abort();  // the start cannot be checked without a state
  }
  return 0;
}
