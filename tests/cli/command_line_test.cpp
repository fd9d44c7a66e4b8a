// Every apflight command line keeps the documented exit status: 0 for --help, 2 for bad input
// (no or an unknown subcommand, an unknown option, a value out of its range), never CLI11's own
// codes; --help shows the defaults.
#include <gtest/gtest.h>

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
        "bin/apflight-sitl --speed 100", "bin/apflight-sitl --no-such-option"}) {
    std::string out;
    EXPECT_EQ(status(cmd, &out), 2) << cmd << ": " << out;
  }
}

TEST(CommandLine, HelpExitsWith0AndShowsTheDefaults) {
  std::string out;
  EXPECT_EQ(status("bin/apflight-sitl --help", &out), 0) << out;
  EXPECT_NE(out.find("--airframe TEXT=lyu_global"), std::string::npos) << out;
  EXPECT_EQ(status("bin/apflight-plan --help", &out), 0) << out;
  EXPECT_EQ(status("bin/apflight-ulog --help", &out), 0) << out;
  EXPECT_EQ(status("bin/apflight-gcs --help", &out), 0) << out;
}

}  // namespace
