#pragma once
// A SITL vehicle process for the link tests: `apflight-sitl --offboard` in the background
// (DDS on loopback), its output in test_runs/<name>, killed (if still running) when the test
// ends.
#include <sys/types.h>

#include <nlohmann/json.hpp>
#include <string>

namespace apflight::test_support {

// APFLIGHT_SOURCE_DIR (ctest sets it), or "..".
std::string source_dir();
// "CYCLONEDDS_URI=file://<source>/config/dds/cyclonedds_loopback.xml " (a command prefix).
std::string dds_env();

class VehicleProcess {
 public:
  // extra: further apflight-sitl options.
  VehicleProcess(const std::string& name, int domain, const std::string& extra);
  ~VehicleProcess();
  VehicleProcess(const VehicleProcess&) = delete;
  VehicleProcess& operator=(const VehicleProcess&) = delete;

  bool started() const { return pid_ > 0; }
  // Waits up to timeout_s for the process to end; its exit status, or -1.
  int wait(double timeout_s);
  nlohmann::json metrics() const;  // metrics.json, or null
  std::string log() const;         // what it printed
  const std::string& out() const { return out_; }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string out_;
};

}  // namespace apflight::test_support
