// SPDX-License-Identifier: BSD-3-Clause
// Cross-vendor interoperability: vehicle_state written by the Cyclone DDS bridge of a SITL
// vehicle process is received by a Fast DDS subscriber process (fastddsgen types from the same
// IDL) and decodes to exactly the values a Cyclone reader receives. Loopback only.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "apflight_gcs/gcs_link.hpp"
#include "tests/support/run_command.hpp"

extern char** environ;

namespace {

std::string source_dir() {
  const char* s = std::getenv("APFLIGHT_SOURCE_DIR");
  return s ? s : "..";
}

std::string decoded_line(const apflight::msg::VehicleState& s) {
  char buf[512];
  std::snprintf(
      buf, sizeof(buf), "%llu %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %d%d%d%d",
      static_cast<unsigned long long>(s.timestamp), s.position_m[0], s.position_m[1],
      s.position_m[2], s.q[0], s.q[1], s.q[2], s.q[3], s.velocity_mps[0], s.velocity_mps[1],
      s.velocity_mps[2], s.attitude_valid, s.velocity_valid, s.position_valid, s.dead_reckoning);
  return buf;
}

}  // namespace

TEST(DdsInterop, FastDdsSubscriberDecodesTheCycloneBridgesVehicleState) {
  const std::string uri = "file://" + source_dir() + "/config/dds/cyclonedds_loopback.xml";
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  std::filesystem::create_directories("test_runs/dds_interop");
  const std::string cmd =
      "exec bin/apflight-sitl --offboard --quiet --time-factor 2 --max-time 60 "
      "--out test_runs/dds_interop --param DDS_DOMAIN=63 > test_runs/dds_interop/sitl.log 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t vehicle = -1;
  ASSERT_EQ(posix_spawn(&vehicle, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ),
            0);

  apflight::gcs::GcsLink cyclone;
  std::string err;
  ASSERT_TRUE(cyclone.open(63, "", 20.0, &err)) << err;
  std::map<uint64_t, std::string> seen;  // Cyclone's decoding, by timestamp
  cyclone.set_observer([&](const apflight::gcs::Received& r) {
    if (r.entry->id != apflight::msg::TopicId::vehicle_state) return;
    const auto* s = static_cast<const apflight::msg::VehicleState*>(r.data);
    seen[s->timestamp] = decoded_line(*s);
  });
  std::string fast_out;
  int fast_rc = -1;
  std::atomic<bool> fast_done{false};
  std::thread fast([&] {
    fast_rc =
        apflight::test_support::run_command("bin/fastdds-vehicle-state-sub 63 rt/" +
                                                cyclone.vehicle() + "/fmu/out/vehicle_state 100 30",
                                            &fast_out);
    fast_done = true;
  });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(40);
  while (!fast_done && std::chrono::steady_clock::now() < until) {
    cyclone.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  fast.join();
  kill(vehicle, SIGTERM);
  waitpid(vehicle, nullptr, 0);

  ASSERT_EQ(fast_rc, 0) << fast_out;
  std::istringstream lines(fast_out);
  std::string line;
  int matched = 0, lines_read = 0;
  uint64_t previous = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] < '0' || line[0] > '9') continue;  // the peer's notes
    ++lines_read;
    const uint64_t ts = std::stoull(line.substr(0, line.find(' ')));
    const auto it = seen.find(ts);
    ASSERT_NE(it, seen.end()) << "Fast DDS got a sample Cyclone did not: " << line;
    EXPECT_EQ(it->second, line);  // bit-exact doubles, same flags
    if (it->second == line) ++matched;
    if (previous != 0) {
      EXPECT_EQ(ts - previous, 20000u) << "50 Hz in vehicle time";
    }
    previous = ts;
  }
  EXPECT_EQ(lines_read, 100);
  EXPECT_EQ(matched, 100);
}
