// SPDX-License-Identifier: BSD-3-Clause
#include "offboard_validation/offboard_validation.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace apflight::offboard_validation {

namespace {

Verdict refuse(Reason r, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
Verdict refuse(Reason r, const char* fmt, ...) {
  Verdict v;
  v.reason = r;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(v.text, sizeof(v.text), fmt, ap);
  va_end(ap);
  return v;
}

// p(s) of one piece, one axis (Horner).
double piece_position(const double* c, int coeffs_per_piece, int axis, double s) {
  double p = 0.0;
  for (int k = coeffs_per_piece - 1; k >= 0; --k) p = p * s + c[k * 3 + axis];
  return p;
}

}  // namespace

const char* to_string(Reason r) {
  switch (r) {
    case Reason::kNone: return "accepted";
    case Reason::kNonFinite: return "non-finite number";
    case Reason::kUnknownCommand: return "unknown command";
    case Reason::kParamOutOfRange: return "parameter out of range";
    case Reason::kBadPieceCount: return "bad piece count";
    case Reason::kBadDuration: return "bad piece duration";
    case Reason::kTooLong: return "trajectory too long";
    case Reason::kCoefficientTooLarge: return "coefficient too large";
    case Reason::kStartMismatch: return "start position is not p(0)";
    case Reason::kDiscontinuous: return "pieces do not join";
    case Reason::kStartFarFromVehicle: return "start too far from the vehicle";
    case Reason::kNoVehicleState: return "no valid vehicle state";
    case Reason::kBadName: return "bad name";
    case Reason::kCount: break;
  }
  return "unknown reason";
}

Verdict check_command(uint16_t command, const double (&param)[4], const CommandRule* rules,
                      int rule_count) {
  const CommandRule* rule = nullptr;
  for (int i = 0; i < rule_count; ++i) {
    if (rules[i].code == command) rule = &rules[i];
  }
  if (rule == nullptr) return refuse(Reason::kUnknownCommand, "unknown command %u", command);
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(param[i])) return refuse(Reason::kNonFinite, "param[%d] is not finite", i);
  }
  if (param[0] < rule->param0_min || param[0] > rule->param0_max) {
    return refuse(Reason::kParamOutOfRange, "param[0] %.3g outside [%g, %g]", param[0],
                  rule->param0_min, rule->param0_max);
  }
  return Verdict{};
}

Verdict check_mission_request(uint8_t kind, uint8_t max_kind, long text_length, long capacity,
                              const double (&target_ned_m)[3]) {
  if (kind > max_kind) return refuse(Reason::kParamOutOfRange, "mission kind %u unknown", kind);
  if (text_length < 0 || text_length >= capacity) {
    return refuse(Reason::kParamOutOfRange, "mission text length %ld not in 0..%ld", text_length,
                  capacity - 1);
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(target_ned_m[i]))
      return refuse(Reason::kNonFinite, "target_ned_m[%d] is not finite", i);
  }
  return Verdict{};
}

Verdict check_trajectory(const TrajectoryView& t, const VehiclePosition& vehicle,
                         const TrajectoryLimits& limits) {
  if (t.piece_count < 1 || t.piece_count > t.capacity) {
    return refuse(Reason::kBadPieceCount, "piece count %ld not in 1..%d", t.piece_count,
                  t.capacity);
  }
  const int n = static_cast<int>(t.piece_count);
  const int stride = t.coeffs_per_piece * 3;
  double total_s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = t.duration_s[i];
    if (!std::isfinite(d)) return refuse(Reason::kNonFinite, "duration_s[%d] is not finite", i);
    if (d < limits.min_piece_s || d > limits.max_piece_s) {
      return refuse(Reason::kBadDuration, "duration_s[%d] = %.3g s not in [%g, %g]", i, d,
                    limits.min_piece_s, limits.max_piece_s);
    }
    total_s += d;
  }
  if (total_s > limits.max_total_s) {
    return refuse(Reason::kTooLong, "total %.1f s above %.0f s", total_s, limits.max_total_s);
  }
  for (int j = 0; j < n * stride; ++j) {
    const double c = t.coefficients[j];
    if (!std::isfinite(c)) {
      return refuse(Reason::kNonFinite, "coefficient of piece %d is not finite", j / stride);
    }
    if (std::fabs(c) > limits.max_abs_coefficient) {
      return refuse(Reason::kCoefficientTooLarge, "coefficient of piece %d is %.3g", j / stride, c);
    }
  }
  for (int a = 0; a < 3; ++a) {
    const double s = t.start_position_m[a];
    if (!std::isfinite(s)) return refuse(Reason::kNonFinite, "start_position_m is not finite");
    if (std::fabs(s - t.coefficients[a]) > limits.start_match_tol_m) {
      return refuse(Reason::kStartMismatch, "start_position_m[%d] is %.3f m from p(0)", a,
                    s - t.coefficients[a]);
    }
  }
  for (int i = 0; i + 1 < n; ++i) {
    const double* c = t.coefficients + i * stride;
    for (int a = 0; a < 3; ++a) {
      const double gap = piece_position(c, t.coeffs_per_piece, a, t.duration_s[i]) - c[stride + a];
      if (!(std::fabs(gap) <= limits.continuity_tol_m)) {
        return refuse(Reason::kDiscontinuous, "pieces %d and %d are %.3g m apart", i, i + 1, gap);
      }
    }
  }
  if (!vehicle.valid) return refuse(Reason::kNoVehicleState, "no valid state estimate");
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double e = t.start_position_m[a] - vehicle.position_m[a];
    d2 += e * e;
  }
  const double dist = std::sqrt(d2);
  if (!(dist <= limits.max_start_distance_m)) {
    return refuse(Reason::kStartFarFromVehicle, "start %.1f m from the vehicle (max %.1f m)", dist,
                  limits.max_start_distance_m);
  }
  return Verdict{};
}

Verdict check_parameter_request(uint8_t kind, const char* name, std::size_t name_size,
                                double value) {
  using K = ParameterRequestKind;
  if (kind != static_cast<uint8_t>(K::kGet) && kind != static_cast<uint8_t>(K::kSet) &&
      kind != static_cast<uint8_t>(K::kList))
    return refuse(Reason::kUnknownCommand, "unknown parameter request kind %u", kind);
  std::size_t length = 0;
  while (length < name_size && name[length] != '\0') ++length;
  if (length == name_size) return refuse(Reason::kBadName, "parameter name not NUL-terminated");
  if (kind == static_cast<uint8_t>(K::kSet)) {
    if (length == 0) return refuse(Reason::kBadName, "parameter set without a name");
    if (!std::isfinite(value)) return refuse(Reason::kNonFinite, "parameter value is not finite");
  }
  return {};
}

}  // namespace apflight::offboard_validation
