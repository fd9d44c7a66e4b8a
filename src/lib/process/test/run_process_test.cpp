// SPDX-License-Identifier: BSD-3-Clause
#include "process/run_process.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace apflight::process {
namespace {

TEST(RunProcess, ReportsTheExitStatusOfAProgramFoundOnPath) {
  const ProcessResult ok = run_process({"sh", "-c", "exit 0"});
  EXPECT_TRUE(ok.ok());
  EXPECT_TRUE(ok.error.empty());
  const ProcessResult failed = run_process({"sh", "-c", "exit 3"});
  EXPECT_TRUE(failed.started);
  EXPECT_EQ(failed.exit_status, 3);
  EXPECT_FALSE(failed.ok());
  EXPECT_NE(failed.error.find("status 3"), std::string::npos) << failed.error;
}

TEST(RunProcess, PassesArgumentsWithoutAShell) {
  // A path with a space and shell characters reaches the program as one argument, unexpanded.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "apflight run $HOME";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "a;b && c").string();
  const ProcessResult r = run_process({"touch", file});
  EXPECT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(std::filesystem::exists(file));
  std::filesystem::remove_all(dir);
}

TEST(RunProcess, MissingProgramIsAClearError) {
  const ProcessResult r = run_process({"/nonexistent/apflight-python3", "x.py"});
  EXPECT_FALSE(r.started);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("/nonexistent/apflight-python3"), std::string::npos) << r.error;
  const ProcessResult on_path = run_process({"apflight-no-such-program-on-path"});
  EXPECT_FALSE(on_path.started);
  EXPECT_NE(on_path.error.find("apflight-no-such-program-on-path"), std::string::npos);
  EXPECT_FALSE(run_process({}).ok());
}

}  // namespace
}  // namespace apflight::process
