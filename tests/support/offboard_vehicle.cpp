// SPDX-License-Identifier: BSD-3-Clause
#include "tests/support/offboard_vehicle.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace apflight::test_support {

namespace fs = std::filesystem;

std::string loopback_dds_uri() {
  const char* s = std::getenv("APFLIGHT_SOURCE_DIR");
  return "file://" + std::string(s ? s : "..") + "/config/dds/cyclonedds_loopback.xml";
}

std::string loopback_dds_env() {
  return "CYCLONEDDS_URI=" + loopback_dds_uri() + " ";
}

VehicleProcess::VehicleProcess(const std::string& name, int domain, const std::string& extra) {
  out_ = "test_runs/" + name;
  fs::remove_all(out_);
  fs::create_directories(out_);
  const std::string cmd = loopback_dds_env() + "exec bin/apflight-sitl --offboard --quiet --out " +
                          out_ + " --param DDS_DOMAIN=" + std::to_string(domain) + " " + extra +
                          " > " + out_ + "/sitl.log 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    pid_ = -1;
}

VehicleProcess::~VehicleProcess() {
  if (pid_ > 0 && !exited_) {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
}

int VehicleProcess::wait(double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

nlohmann::json VehicleProcess::metrics() const {
  std::ifstream f(out_ + "/metrics.json");
  return f ? nlohmann::json::parse(f, nullptr, false) : nlohmann::json();
}

std::string VehicleProcess::log() const {
  std::ifstream f(out_ + "/sitl.log");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace apflight::test_support
