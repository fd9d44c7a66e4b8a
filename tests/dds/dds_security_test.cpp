// SPDX-License-Identifier: BSD-3-Clause
// DDS Security on the offboard link (tools/dds_security): a vehicle process with the test PKI's
// identity, governance and permissions. An unauthenticated participant on the same domain still
// reads the open telemetry, but cannot have a command accepted nor read the protected fmu/in
// topics; an authorised ground station (apflight-gcs with its identity) arms the vehicle.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "apflight/msg/topics.hpp"
#include "apflight_gcs/gcs_link.hpp"
#include "dds_topics/dds_participant.hpp"
#include "tests/support/run_command.hpp"

extern char** environ;

namespace {

std::string source_dir() {
  const char* s = std::getenv("APFLIGHT_SOURCE_DIR");
  return s ? s : "..";
}

}  // namespace

TEST(DdsSecurity, OnlyAnAuthorisedGroundStationCommandsTheVehicle) {
  namespace fs = std::filesystem;
  using apflight::gcs::monotonic_us;
  const std::string dir = fs::absolute("test_runs/dds_security").string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string out;
  ASSERT_EQ(apflight::test_support::run_command(
                source_dir() + "/tools/dds_security/make_test_pki.sh " + dir + "/pki", &out),
            0)
      << out;
  const std::string loopback = "file://" + source_dir() + "/config/dds/cyclonedds_loopback.xml";
  const std::string vehicle_uri = loopback + ",file://" + dir + "/pki/vehicle1.xml";
  const std::string gcs_uri = loopback + ",file://" + dir + "/pki/gcs1.xml";
  const std::string cmd =
      "CYCLONEDDS_URI=" + vehicle_uri +
      " exec bin/apflight-sitl --offboard --quiet --time-factor 2 --max-time 60 "
      "--param DDS_DOMAIN=64 --out " +
      dir + " > " + dir + "/sitl.log 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t vehicle = -1;
  ASSERT_EQ(posix_spawn(&vehicle, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ),
            0);

  // This process: no credentials, readers only (a writer here would match its own readers).
  setenv("CYCLONEDDS_URI", loopback.c_str(), 1);
  namespace dds = apflight::dds;
  const dds_entity_t participant = dds_create_participant(64, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  auto reader_of = [&](const char* topic, dds::Direction d) {
    const dds::TopicEntry* e = dds::find_entry(topic, d);
    if (e == nullptr) return static_cast<dds_entity_t>(-1);
    dds_qos_t* qos = dds::create_qos(e->qos);
    const dds_entity_t r = dds_create_reader(
        participant, dds::create_topic(participant, *e, "vehicle1"), qos, nullptr);
    dds_delete_qos(qos);
    return r;
  };
  const dds_entity_t status_reader = reader_of("commander_status", dds::Direction::kOut);
  ASSERT_GT(status_reader, 0);
  apflight::msg::CommanderStatus status{};
  bool have_status = false;
  auto read_status = [&] {
    void* samples[1] = {&status};
    dds_sample_info_t info;
    while (dds_take(status_reader, samples, &info, 1, 1) > 0)
      have_status = have_status || info.valid_data;
  };
  // Telemetry is open: the unauthenticated participant reads it.
  for (uint64_t until = monotonic_us() + 20000000; monotonic_us() < until && !have_status;) {
    read_status();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(have_status) << "no telemetry without credentials";

  // A ground station without credentials: the vehicle never matches its command writer.
  EXPECT_NE(apflight::test_support::run_command(
                "CYCLONEDDS_URI=" + loopback +
                    " bin/apflight-gcs --domain 64 --vehicle vehicle1 --timeout 3 arm",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("does not take commands"), std::string::npos) << out;
  read_status();
  EXPECT_FALSE(status.armed);

  // An unauthenticated reader of the protected command topic, while the authorised ground
  // station (its own process and identity) arms the vehicle.
  const dds_entity_t spy = reader_of("vehicle_command", dds::Direction::kIn);
  ASSERT_GT(spy, 0);
  const int rc = apflight::test_support::run_command(
      "CYCLONEDDS_URI=" + gcs_uri +
          " bin/apflight-gcs --domain 64 --vehicle vehicle1 --timeout 15 arm",
      &out);
  EXPECT_EQ(rc, 0) << out;
  for (uint64_t until = monotonic_us() + 5000000; monotonic_us() < until && !status.armed;) {
    read_status();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(status.armed);
  dds_subscription_matched_status_t matched{};
  ASSERT_EQ(dds_get_subscription_matched_status(spy, &matched), DDS_RETCODE_OK);
  EXPECT_EQ(matched.total_count, 0u);
  apflight::msg::VehicleCommand leaked{};
  void* samples[1] = {&leaked};
  dds_sample_info_t info;
  EXPECT_EQ(dds_take(spy, samples, &info, 1, 1), 0);
  dds_delete(participant);
  kill(vehicle, SIGTERM);
  waitpid(vehicle, nullptr, 0);
}
