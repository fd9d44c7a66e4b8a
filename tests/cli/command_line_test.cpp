// SPDX-License-Identifier: BSD-3-Clause
// Every apflight command line keeps the documented exit status: 0 for --help, 2 for bad input
// (no or an unknown subcommand, an unknown option, a value out of its range), never CLI11's own
// codes; --help shows the defaults.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/support/run_command.hpp"

namespace {

using apflight::test_support::run_command;

int status(const std::string& command, std::string* out = nullptr) {
  std::string o;
  const int rc = run_command(command + " 2>&1", &o);
  if (out != nullptr) *out = o;
  return rc;
}

TEST(CommandLine, BadInputExitsWith2OnEveryProgram) {
  for (const char* cmd :
       {"bin/apflight-gcs", "bin/apflight-gcs no-such-subcommand",
        "bin/apflight-gcs watch --no-such-option", "bin/apflight-ulog",
        "bin/apflight-ulog frobnicate", "bin/apflight-ulog info", "bin/apflight-plan",
        "bin/apflight-plan --scenario circle --out x.json "
        "--no-such-option",
        "bin/apflight-sitl --speed 100", "bin/apflight-sitl --no-such-option",
        "bin/apflight-sitl --airframe-file /nonexistent/airframe.yaml --no-plots --quiet",
        "bin/apflight-airframe", "bin/apflight-airframe check /nonexistent/airframe.yaml",
        "bin/apflight-airframe generate --count 0"}) {
    std::string out;
    EXPECT_EQ(status(cmd, &out), 2) << cmd << ": " << out;
  }
}

// A HITL link that cannot work is refused before the simulator waits for a board.
TEST(CommandLine, BadHitlLinksExitWith2) {
  const std::string base =
      "bin/apflight-sitl --scenario hover --quiet --no-plots --out test_runs/cli_hitl ";
  for (const char* args : {"--hitl udp:nohost:14560", "--hitl udp:127.0.0.1:0",
                           "--hitl pty --param HIL_SER_BAUD=57600", "--hitl pty --hitl-gap 3",
                           "--hitl pty --hitl-gap 3:20", "--hitl pty --fault gust@1:3"}) {
    std::string out;
    EXPECT_EQ(status(base + args, &out), 2) << args << ": " << out;
    EXPECT_NE(out.find("hitl"), std::string::npos) << args << ": " << out;
  }
}

TEST(CommandLine, ABoardWhoseModuleCannotStartDoesNotFly) {
  // The link is not there, or its parameters contradict each other: exit 1, said, at once.
  for (const char* args : {"--hitl /dev/apflight_no_such_tty",
                           "--hitl /dev/null --param HIL_GAP_MS=300 --param HIL_LOST_MS=200"}) {
    std::string out;
    EXPECT_EQ(
        status(std::string("bin/apflight --no-realtime --log-dir test_runs/cli_board ") + args,
               &out),
        1)
        << args << ": " << out;
    EXPECT_NE(out.find("module hitl failed to start"), std::string::npos) << args << ": " << out;
    EXPECT_NE(out.find("not flying"), std::string::npos) << args << ": " << out;
  }
}

TEST(CommandLine, HelpExitsWith0AndShowsTheDefaults) {
  std::string out;
  EXPECT_EQ(status("bin/apflight-sitl --help", &out), 0) << out;
  EXPECT_NE(out.find("--airframe TEXT=lyu_global"), std::string::npos) << out;
  EXPECT_NE(out.find("Exit status: 0 flown, 1 crashed or failed, 2 bad input"), std::string::npos)
      << out;
  // Every app's --help ends with its exit codes.
  for (const char* app : {"bin/apflight-plan", "bin/apflight-ulog", "bin/apflight-gcs",
                          "bin/apflight-airframe", "bin/apflight-dds-bench", "bin/apflight"}) {
    EXPECT_EQ(status(std::string(app) + " --help", &out), 0) << app << ": " << out;
    EXPECT_NE(out.find("Exit status: 0 "), std::string::npos) << app << ": " << out;
    EXPECT_NE(out.find(", 2 bad input"), std::string::npos) << app << ": " << out;
  }
}

// Output folders are made; a topic the log does not hold is an error, not an empty export.
TEST(CommandLine, OutputFoldersAreMadeAndUnknownTopicsRejected) {
  std::string out;
  ASSERT_EQ(status("rm -rf test_runs/cli && bin/apflight-plan --scenario hover "
                   "--out test_runs/cli/new/dir/traj.json",
                   &out),
            0)
      << out;
  EXPECT_EQ(status("test -s test_runs/cli/new/dir/traj.json && test -s "
                   "test_runs/cli/new/dir/plan_metrics.json"),
            0);
  ASSERT_EQ(
      status("bin/apflight-sitl --scenario hover --quiet --no-plots --out test_runs/cli/log", &out),
      0)
      << out;
  const std::string log = "test_runs/cli/log/flight_000.ulg";
  EXPECT_EQ(status("bin/apflight-ulog csv " + log + " test_runs/cli/csv/a/b --topics vehicle_state",
                   &out),
            0)
      << out;
  EXPECT_EQ(status("test -s test_runs/cli/csv/a/b/vehicle_state.csv"), 0);
  EXPECT_EQ(
      status("bin/apflight-ulog csv " + log + " test_runs/cli/csv2 --topics no_such_topic", &out),
      2)
      << out;
  EXPECT_NE(out.find("no_such_topic"), std::string::npos) << out;
  EXPECT_NE(out.find("vehicle_state"), std::string::npos) << out;  // says what it holds
}

// The flight figures of a log without simulator truth (a real flight): the state estimate is
// plotted, the truth-only sideslip figure is left out, nothing fails.
TEST(CommandLine, FlightFiguresWithoutSimulatorTruth) {
  std::string out;
  const char* dir = "test_runs/cli_plot";
  ASSERT_EQ(
      status(std::string("rm -rf ") + dir + " && bin/apflight-sitl --scenario hover --quiet " +
                 "--no-plots --out " + dir + " && bin/apflight-ulog csv " + dir +
                 "/flight_000.ulg " + dir + "/csv && rm " + dir + "/csv/sim_ground_truth.csv",
             &out),
      0)
      << out;
  const char* source = std::getenv("APFLIGHT_SOURCE_DIR");
  ASSERT_NE(source, nullptr);
  // The interpreter apflight-sitl starts the figures with.
  EXPECT_EQ(
      status(std::string("/usr/bin/python3 ") + source + "/tools/plot_flight.py " + dir, &out), 0)
      << out;
  for (const char* png : {"top_view.png", "position_error.png", "attitude.png", "wind.png"})
    EXPECT_EQ(status(std::string("test -s ") + dir + "/" + png), 0) << png;
  EXPECT_NE(status(std::string("test -e ") + dir + "/sideslip.png"), 0);
}

// apflight-sitl draws its figures itself (ULog -> CSV -> plot_flight.py, no shell); an
// interpreter that does not exist is a warning that names it, and the flight still counts.
TEST(CommandLine, SitlFiguresAndAMissingInterpreter) {
  std::string out;
  const std::string dir = "test_runs/cli_figures";
  const std::string fly = "bin/apflight-sitl --scenario hover --quiet --out " + dir;
  ASSERT_EQ(status("rm -rf " + dir + " && " + fly, &out), 0) << out;
  EXPECT_EQ(status("test -s " + dir + "/top_view.png"), 0) << out;
  ASSERT_EQ(status("rm -rf " + dir + " && APFLIGHT_PYTHON=/nonexistent/python3 " + fly, &out), 0)
      << out;
  EXPECT_NE(out.find("plotting failed: figures: cannot run '/nonexistent/python3'"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("set APFLIGHT_PYTHON"), std::string::npos) << out;
  EXPECT_EQ(status("test -s " + dir + "/csv/vehicle_state.csv"), 0);  // the step before ran
  EXPECT_NE(status("test -e " + dir + "/top_view.png"), 0);
}

}  // namespace
