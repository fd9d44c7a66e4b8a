// SPDX-License-Identifier: BSD-3-Clause
#include "offboard_validation/offboard_validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace ov = apflight::offboard_validation;

namespace {

constexpr int kCapacity = 64;
constexpr int kCoeffs = 8;

// Two pieces of a straight climb-free line along north at 1 m/s, 2 s each, from (0, 0, -5).
struct Sample {
  double duration_s[kCapacity] = {};
  double coefficients[kCapacity * kCoeffs * 3] = {};
  double start_position_m[3] = {0.0, 0.0, -5.0};
  long piece_count = 2;

  Sample() {
    for (int i = 0; i < 2; ++i) {
      duration_s[i] = 2.0;
      double* c = coefficients + i * kCoeffs * 3;
      c[0] = 2.0 * i;  // p(0) north
      c[2] = -5.0;     // p(0) down
      c[3] = 1.0;      // velocity north
    }
  }
  ov::TrajectoryView view() const {
    return {piece_count, kCapacity, kCoeffs, duration_s, coefficients, start_position_m};
  }
};

ov::VehiclePosition at(double n, double e, double d) {
  ov::VehiclePosition v;
  v.valid = true;
  v.position_m[0] = n;
  v.position_m[1] = e;
  v.position_m[2] = d;
  return v;
}

ov::Reason check(const Sample& s, const ov::VehiclePosition& v = at(0.0, 0.0, -5.0)) {
  const ov::Verdict r = ov::check_trajectory(s.view(), v, ov::TrajectoryLimits{});
  EXPECT_EQ(r.ok(), r.text[0] == '\0') << r.text;
  return r.reason;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST(OffboardValidation, AcceptsAValidTrajectory) {
  EXPECT_EQ(check(Sample{}), ov::Reason::kNone);
  // 19 m away is inside the default 20 m.
  EXPECT_EQ(check(Sample{}, at(19.0, 0.0, -5.0)), ov::Reason::kNone);
}

TEST(OffboardValidation, RejectsBadPieceCounts) {
  Sample s;
  for (long n : {0L, -1L, 65L, 1000000L}) {
    s.piece_count = n;
    EXPECT_EQ(check(s), ov::Reason::kBadPieceCount) << n;
  }
  s.piece_count = 1;
  EXPECT_EQ(check(s), ov::Reason::kNone);
}

TEST(OffboardValidation, RejectsBadDurations) {
  for (double d : {-1.0, 0.0, 0.001, 121.0}) {
    Sample s;
    s.duration_s[1] = d;
    EXPECT_EQ(check(s), ov::Reason::kBadDuration) << d;
  }
  Sample s;
  s.duration_s[0] = kNaN;
  EXPECT_EQ(check(s), ov::Reason::kNonFinite);
  s.duration_s[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check(s), ov::Reason::kNonFinite);
}

TEST(OffboardValidation, RejectsTooLongInTotal) {
  Sample s;
  s.piece_count = 10;
  for (int i = 0; i < 10; ++i) {
    s.duration_s[i] = 100.0;
    double* c = s.coefficients + i * kCoeffs * 3;
    c[0] = 0.0;
    c[2] = -5.0;  // hover in place: pieces join
    c[3] = 0.0;
  }
  EXPECT_EQ(check(s), ov::Reason::kTooLong);
  s.piece_count = 9;  // 900 s is the limit
  EXPECT_EQ(check(s), ov::Reason::kNone);
}

TEST(OffboardValidation, RejectsBadCoefficients) {
  Sample s;
  s.coefficients[1 * kCoeffs * 3 + 7 * 3 + 1] = kNaN;  // last coefficient of piece 1
  EXPECT_EQ(check(s), ov::Reason::kNonFinite);
  Sample big;
  big.coefficients[5] = 2.0e6;
  EXPECT_EQ(check(big), ov::Reason::kCoefficientTooLarge);
  // Slots beyond piece_count are not looked at.
  Sample unused;
  unused.coefficients[5 * kCoeffs * 3] = kNaN;
  EXPECT_EQ(check(unused), ov::Reason::kNone);
}

TEST(OffboardValidation, RejectsAStartThatIsNotPZero) {
  Sample s;
  s.start_position_m[1] = 0.5;
  EXPECT_EQ(check(s), ov::Reason::kStartMismatch);
  s.start_position_m[1] = kNaN;
  EXPECT_EQ(check(s), ov::Reason::kNonFinite);
}

TEST(OffboardValidation, RejectsPiecesThatDoNotJoin) {
  Sample s;
  s.coefficients[1 * kCoeffs * 3 + 0] = 2.5;  // piece 1 starts 0.5 m past piece 0's end
  EXPECT_EQ(check(s), ov::Reason::kDiscontinuous);
}

TEST(OffboardValidation, RejectsAStartFarFromTheVehicle) {
  EXPECT_EQ(check(Sample{}, at(0.0, 21.0, -5.0)), ov::Reason::kStartFarFromVehicle);
  EXPECT_EQ(check(Sample{}, at(kNaN, 0.0, -5.0)), ov::Reason::kStartFarFromVehicle);
  EXPECT_EQ(check(Sample{}, ov::VehiclePosition{}), ov::Reason::kNoVehicleState);
}

TEST(OffboardValidation, ReasonsHaveText) {
  for (int i = 0; i < static_cast<int>(ov::Reason::kCount); ++i) {
    EXPECT_STRNE(ov::to_string(static_cast<ov::Reason>(i)), "unknown reason") << i;
  }
}

TEST(OffboardValidation, Commands) {
  const ov::CommandRule rules[] = {{1, 0.0, 0.0}, {3, 0.0, 100.0}};
  double p[4] = {0.0, 0.0, 0.0, 0.0};
  EXPECT_TRUE(ov::check_command(1, p, rules, 2).ok());
  const ov::Verdict unknown = ov::check_command(9, p, rules, 2);
  EXPECT_EQ(unknown.reason, ov::Reason::kUnknownCommand);
  EXPECT_STREQ(unknown.text, "unknown command 9");
  p[0] = 10.0;
  EXPECT_TRUE(ov::check_command(3, p, rules, 2).ok());
  EXPECT_EQ(ov::check_command(1, p, rules, 2).reason, ov::Reason::kParamOutOfRange);
  p[0] = 101.0;
  EXPECT_EQ(ov::check_command(3, p, rules, 2).reason, ov::Reason::kParamOutOfRange);
  p[0] = 0.0;
  p[3] = kNaN;
  EXPECT_EQ(ov::check_command(3, p, rules, 2).reason, ov::Reason::kNonFinite);
  p[3] = 0.0;
  p[0] = kNaN;  // NaN must not slip through the range comparison
  EXPECT_EQ(ov::check_command(3, p, rules, 2).reason, ov::Reason::kNonFinite);
}

TEST(OffboardValidation, ParameterRequests) {
  constexpr uint8_t kGet = 1, kSet = 2, kList = 3;
  const char name[17] = "MAV_RATE_ATT";
  const char empty[17] = {};
  char unterminated[17];
  std::memset(unterminated, 'A', sizeof(unterminated));
  EXPECT_TRUE(ov::check_parameter_request(kGet, name, sizeof(name), 0.0).ok());
  EXPECT_TRUE(ov::check_parameter_request(kGet, empty, sizeof(empty), kNaN).ok());  // by index
  EXPECT_TRUE(ov::check_parameter_request(kList, empty, sizeof(empty), 0.0).ok());
  EXPECT_TRUE(ov::check_parameter_request(kSet, name, sizeof(name), 12.5).ok());
  EXPECT_EQ(ov::check_parameter_request(0, name, sizeof(name), 0.0).reason,
            ov::Reason::kUnknownCommand);
  EXPECT_EQ(ov::check_parameter_request(4, name, sizeof(name), 0.0).reason,
            ov::Reason::kUnknownCommand);
  EXPECT_EQ(ov::check_parameter_request(kSet, name, sizeof(name), kNaN).reason,
            ov::Reason::kNonFinite);
  EXPECT_EQ(ov::check_parameter_request(kSet, empty, sizeof(empty), 1.0).reason,
            ov::Reason::kBadName);
  EXPECT_EQ(ov::check_parameter_request(kGet, unterminated, sizeof(unterminated), 0.0).reason,
            ov::Reason::kBadName);
  EXPECT_EQ(ov::check_parameter_request(kList, unterminated, sizeof(unterminated), 0.0).reason,
            ov::Reason::kBadName);
}

TEST(OffboardValidation, MissionRequests) {
  const double target[3] = {10.0, 0.0, -10.0};
  EXPECT_TRUE(ov::check_mission_request(0, 2, 100, 3072, target).ok());
  EXPECT_TRUE(ov::check_mission_request(2, 2, 0, 3072, target).ok());
  EXPECT_EQ(ov::check_mission_request(3, 2, 0, 3072, target).reason, ov::Reason::kParamOutOfRange);
  // The text must leave room for its NUL.
  EXPECT_EQ(ov::check_mission_request(0, 2, 3072, 3072, target).reason,
            ov::Reason::kParamOutOfRange);
  EXPECT_TRUE(ov::check_mission_request(0, 2, 3071, 3072, target).ok());
  const double nan_target[3] = {0.0, std::numeric_limits<double>::infinity(), 0.0};
  const ov::Verdict v = ov::check_mission_request(1, 2, 0, 3072, nan_target);
  EXPECT_EQ(v.reason, ov::Reason::kNonFinite);
  EXPECT_NE(std::strstr(v.text, "target_ned_m[1]"), nullptr) << v.text;
}
