// SPDX-License-Identifier: BSD-3-Clause
#include "param/param.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <limits>

using namespace apflight::param;

class Params : public ::testing::Test {
 protected:
  void SetUp() override { reset_all_to_defaults(); }
};

TEST_F(Params, DefaultsComeFromModuleYaml) {
  EXPECT_TRUE(get_bool(Id::LOG_ENABLE));
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 100.0);
  EXPECT_EQ(get_int(Id::LOG_BUFFER_KB), 4096);
  const Def* d = definition(Id::LOG_RATE_HZ);
  ASSERT_NE(d, nullptr);
  EXPECT_STREQ(d->unit, "Hz");
  EXPECT_STREQ(d->module, "logger");
}

TEST_F(Params, SetValidatesRangeTypeAndFiniteness) {
  const uint32_t c0 = change_count();
  EXPECT_EQ(set(Id::LOG_RATE_HZ, 50.0), SetResult::kOk);
  EXPECT_EQ(change_count(), c0 + 1);
  EXPECT_EQ(set(Id::LOG_RATE_HZ, 1000.0), SetResult::kOutOfRange);
  EXPECT_EQ(set(Id::LOG_RATE_HZ, std::numeric_limits<double>::quiet_NaN()), SetResult::kNotFinite);
  EXPECT_EQ(set(Id::LOG_BUFFER_KB, 100.5), SetResult::kWrongType);
  EXPECT_EQ(set(Id::kInvalid, 1.0), SetResult::kUnknown);
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 50.0);  // failures left it alone
  Id id{};
  ASSERT_TRUE(find("LOG_BUFFER_KB", &id));
  EXPECT_EQ(id, Id::LOG_BUFFER_KB);
  EXPECT_FALSE(find("NOPE", &id));
}

// A command-line NAME=VALUE: set when good, otherwise unchanged and an error that names the
// problem and, for a value, the allowed range, unit and type.
TEST_F(Params, AssignmentFromTheCommandLineSaysWhatIsWrong) {
  std::string err;
  EXPECT_TRUE(set_from_assignment("LOG_RATE_HZ=50", &err)) << err;
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 50.0);
  const Def* d = definition(Id::LOG_RATE_HZ);
  EXPECT_FALSE(set_from_assignment("LOG_RATE_HZ=1000", &err));
  EXPECT_NE(err.find("LOG_RATE_HZ: out of range (1000, allowed"), std::string::npos) << err;
  EXPECT_NE(err.find(" Hz)"), std::string::npos) << err;
  EXPECT_NE(err.find(std::to_string(static_cast<int>(d->max))), std::string::npos) << err;
  EXPECT_FALSE(set_from_assignment("LOG_RATE_HZ=fast", &err));
  EXPECT_NE(err.find("wrong type (fast"), std::string::npos) << err;
  EXPECT_FALSE(set_from_assignment("LOG_BUFFER_KB=1.5", &err));
  EXPECT_NE(err.find("int32"), std::string::npos) << err;
  EXPECT_FALSE(set_from_assignment("NO_SUCH_PARAM=1", &err));
  EXPECT_NE(err.find("unknown parameter 'NO_SUCH_PARAM'"), std::string::npos) << err;
  EXPECT_FALSE(set_from_assignment("LOG_RATE_HZ", &err));
  EXPECT_NE(err.find("expected NAME=VALUE"), std::string::npos) << err;
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 50.0);  // every failure left it alone
}

TEST_F(Params, LoadsAFileAllOrNothingWithFileLineAndName) {
  std::string err;
  EXPECT_TRUE(load_string("LOG_RATE_HZ: 200\nLOG_ENABLE: false\n", "a.yaml", &err)) << err;
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 200.0);
  EXPECT_FALSE(get_bool(Id::LOG_ENABLE));

  // second line bad: the first line must not be applied either
  EXPECT_FALSE(load_string("LOG_RATE_HZ: 10\nLOG_BUFFER_KB: 1\n", "b.yaml", &err));
  EXPECT_EQ(err.rfind("b.yaml:2: LOG_BUFFER_KB: out of range", 0), 0u) << err;
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 200.0);

  EXPECT_FALSE(load_string("LOG_RATE_HZ: 10\nLOG_TYPO: 3\n", "c.yaml", &err));
  EXPECT_EQ(err, "c.yaml:2: LOG_TYPO: unknown parameter");
  EXPECT_FALSE(load_string("LOG_ENABLE: maybe\n", "d.yaml", &err));
  EXPECT_EQ(err.rfind("d.yaml:1: LOG_ENABLE: wrong type", 0), 0u) << err;
  EXPECT_FALSE(load_string("LOG_RATE_HZ: .nan\n", "e.yaml", &err));
  EXPECT_NE(err.find("e.yaml:1: LOG_RATE_HZ"), std::string::npos) << err;
  EXPECT_FALSE(load_string("[1, 2\n", "f.yaml", &err));
  EXPECT_EQ(err.rfind("f.yaml:", 0), 0u) << err;
  EXPECT_FALSE(load_string("- a\n- b\n", "g.yaml", &err));
  EXPECT_TRUE(load_string("", "empty.yaml", &err));
}

TEST_F(Params, LoadFileReportsMissingFile) {
  std::string err;
  EXPECT_FALSE(load_file("/nonexistent/board.params.yaml", &err));
  EXPECT_NE(err.find("/nonexistent/board.params.yaml"), std::string::npos);
  const std::string path = testing::TempDir() + "/p.yaml";
  {
    std::ofstream f(path);
    f << "# comment\nLOG_RATE_HZ: 25.5\n";
  }
  EXPECT_TRUE(load_file(path, &err)) << err;
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 25.5);
  std::remove(path.c_str());
}

// A run-time change (ground station): the range and type rules of set_from_assignment with its
// messages, and in the air only the parameters module.yaml declares in_flight.
TEST_F(Params, RuntimeSetRefusesParametersNotDeclaredInFlightWhileAirborne) {
  ASSERT_TRUE(definition(Id::MAV_RATE_ATT)->in_flight);
  ASSERT_FALSE(definition(Id::LOG_RATE_HZ)->in_flight);
  std::string err;
  EXPECT_EQ(set_at_runtime(Id::MAV_RATE_ATT, 5.0, true, &err), SetResult::kOk);
  EXPECT_DOUBLE_EQ(get(Id::MAV_RATE_ATT), 5.0);
  EXPECT_EQ(set_at_runtime(Id::LOG_RATE_HZ, 50.0, true, &err), SetResult::kNotInFlight);
  EXPECT_NE(err.find("LOG_RATE_HZ: cannot change in flight"), std::string::npos) << err;
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 100.0);
  EXPECT_EQ(set_at_runtime(Id::LOG_RATE_HZ, 50.0, false, &err), SetResult::kOk);
  EXPECT_DOUBLE_EQ(get(Id::LOG_RATE_HZ), 50.0);
  // Range: the command-line message, word for word.
  std::string cli_err;
  EXPECT_FALSE(set_from_assignment("LOG_RATE_HZ=1000", &cli_err));
  EXPECT_EQ(set_at_runtime(Id::LOG_RATE_HZ, 1000.0, false, &err), SetResult::kOutOfRange);
  EXPECT_EQ(err, cli_err);
  EXPECT_EQ(set_at_runtime(Id::LOG_BUFFER_KB, 1.5, false, &err), SetResult::kWrongType);
  EXPECT_NE(err.find("int32"), std::string::npos) << err;
  EXPECT_EQ(set_at_runtime(Id::kInvalid, 1.0, false, &err), SetResult::kUnknown);
}
