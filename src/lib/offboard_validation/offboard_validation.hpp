// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Validation of what an offboard link (ground station, offboard planner) asks the vehicle to do,
// before any of it reaches the bus. Pure functions on plain views of the sample: no DDS, no
// topics, no heap, so the same code runs in the bridge, in unit tests and under a fuzzer.
#include <cstddef>
#include <cstdint>

namespace apflight::offboard_validation {

// Why a sample was refused. The numbering is part of the dds_bridge_status message
// (rejected_by_reason[]); append only.
enum class Reason : uint8_t {
  kNone = 0,
  kNonFinite = 1,             // NaN or Inf in a number
  kUnknownCommand = 2,        // command code not in the accepted set
  kParamOutOfRange = 3,       // a command parameter outside its bounds
  kBadPieceCount = 4,         // no pieces, or more than the message holds
  kBadDuration = 5,           // a piece duration <= its minimum or above its maximum
  kTooLong = 6,               // total duration above the limit
  kCoefficientTooLarge = 7,   // a polynomial coefficient beyond any flyable value
  kStartMismatch = 8,         // start_position_m is not the trajectory's p(0)
  kDiscontinuous = 9,         // consecutive pieces do not join
  kStartFarFromVehicle = 10,  // the trajectory starts too far from the vehicle
  kNoVehicleState = 11,       // no valid state estimate to check the start against
  kBadName = 12,              // a name that is empty or not NUL-terminated in its field
  kCount = 13,
};
const char* to_string(Reason r);

struct Verdict {
  Reason reason = Reason::kNone;
  char text[64] = {};  // human-readable, NUL-terminated (empty when accepted)
  bool ok() const { return reason == Reason::kNone; }
};

// One accepted command code and the bounds of its first parameter (the others must be finite).
struct CommandRule {
  uint16_t code;
  double param0_min;
  double param0_max;
};

// Checks a command against the accepted rules: known code, every parameter finite,
// param[0] within the rule's bounds.
Verdict check_command(uint16_t command, const double (&param)[4], const CommandRule* rules,
                      int rule_count);

struct TrajectoryLimits {
  double min_piece_s = 0.01;
  double max_piece_s = 120.0;
  double max_total_s = 900.0;
  double max_abs_coefficient = 1.0e6;  // m / s^k
  double start_match_tol_m = 0.01;     // start_position_m against p(0)
  double continuity_tol_m = 0.05;      // p_i(T_i) against p_{i+1}(0)
  double max_start_distance_m = 20.0;  // trajectory start against the vehicle position
};

// A trajectory sample as stored in the message: piece i, coefficient k (of s^k), axis a is
// coefficients[(i * coeffs_per_piece + k) * 3 + a].
struct TrajectoryView {
  long piece_count;                // as received (may be anything)
  int capacity;                    // pieces the arrays hold
  int coeffs_per_piece;            // polynomial order + 1
  const double* duration_s;        // [capacity]
  const double* coefficients;      // [capacity * coeffs_per_piece * 3]
  const double* start_position_m;  // [3]
};

struct VehiclePosition {
  bool valid = false;
  double position_m[3] = {0.0, 0.0, 0.0};  // same frame as the trajectory (NED)
};

// Checks, in order: piece count, durations, total time, coefficients, start point against p(0),
// continuity between pieces, start point against the vehicle.
Verdict check_trajectory(const TrajectoryView& t, const VehiclePosition& vehicle,
                         const TrajectoryLimits& limits);

// Parameter requests (the kinds of parameter_request.msg): GET (by name, or by index when
// the name is empty), SET (a name and a finite value) or LIST. The name must be NUL-terminated
// within its name_size-byte field. Whether the name exists and the value is allowed is the
// parameter table's answer, not this check's.
enum class ParameterRequestKind : uint8_t { kGet = 1, kSet = 2, kList = 3 };
Verdict check_parameter_request(uint8_t kind, const char* name, std::size_t name_size,
                                double value);

// A mission request (the planner parses and plans it; here only what the bridge can check
// without planning): a known kind (0..max_kind), a text length within the capacity (leaving
// room for the NUL), a finite goto target.
Verdict check_mission_request(uint8_t kind, uint8_t max_kind, long text_length, long capacity,
                              const double (&target_ned_m)[3]);

}  // namespace apflight::offboard_validation
