// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// An `apflight-sitl --offboard` vehicle process for the DDS tests (the binary in bin/ of the
// test's working directory, the build tree), on loopback only, killed if still running when
// the test ends; and polling a ground link until a condition holds, bounded in wall time.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace apflight::test_support {

// "file://<source>/config/dds/cyclonedds_loopback.xml", and "CYCLONEDDS_URI=<that> " (a
// command prefix).
std::string loopback_dds_uri();
std::string loopback_dds_env();

class VehicleProcess {
 public:
  // Output in test_runs/<name>; extra: more apflight-sitl arguments.
  VehicleProcess(const std::string& name, int domain, const std::string& extra);
  ~VehicleProcess();
  VehicleProcess(const VehicleProcess&) = delete;
  VehicleProcess& operator=(const VehicleProcess&) = delete;
  bool started() const { return pid_ > 0; }
  // Waits up to timeout_s for the process to end; its exit status, or -1.
  int wait(double timeout_s);
  nlohmann::json metrics() const;
  std::string log() const;
  const std::string& out() const { return out_; }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string out_;
};

// Polls the link (apflight::gcs::GcsLink) until pred() or timeout_s (wall); heartbeats
// meanwhile.
template <class Link, class Pred>
bool poll_until(Link& link, double timeout_s, Pred pred) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    link.poll();
    if (pred()) return true;
    link.heartbeat();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace apflight::test_support
