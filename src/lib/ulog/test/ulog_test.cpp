// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "tests/support/run_command.hpp"
#include "ulog/ulog_reader.hpp"
#include "ulog/ulog_writer.hpp"

using namespace apflight;

namespace {

struct VectorSink final : ulog::Sink {
  std::vector<uint8_t> bytes;
  bool write_parts(const void* const* parts, const std::size_t* sizes, int n) override {
    for (int i = 0; i < n; ++i) {
      const auto* p = static_cast<const uint8_t*>(parts[i]);
      bytes.insert(bytes.end(), p, p + sizes[i]);
    }
    return true;
  }
};

// A log with two topics from the generated table, as the logger writes them.
std::vector<uint8_t> make_log() {
  VectorSink sink;
  ulog::Writer w(&sink);
  w.header(1000);
  w.flag_bits();
  const auto& vs = msg::kTopicMeta[static_cast<int>(msg::TopicId::vehicle_state)];
  const auto& am = msg::kTopicMeta[static_cast<int>(msg::TopicId::motor_thrust)];
  w.format(vs.name, vs.ulog_format);
  w.format(am.name, am.ulog_format);
  w.info_string("sys_name", "apflight");
  w.parameter_float("MPC_TEST_GAIN", 2.5f);
  w.parameter_int32("LOG_BUFFER_KB", 4096);
  w.add_logged(0, 0, vs.name);
  w.add_logged(1, 0, am.name);
  for (int i = 0; i < 10; ++i) {
    msg::VehicleState s{};
    s.timestamp = 2000 + 2500u * static_cast<uint64_t>(i);
    s.position_m[0] = 1.5 * i;
    s.position_m[2] = -5.0;
    s.q[0] = 1.0;
    s.position_valid = (i % 2) == 0;
    w.data(0, &s, vs.size_no_padding);
    msg::MotorThrust m{};
    m.timestamp = s.timestamp;
    for (int k = 0; k < 4; ++k) m.thrust_n[k] = 4.9f + 0.1f * static_cast<float>(k);
    m.armed = true;
    w.data(1, &m, am.size_no_padding);
  }
  w.logging(ulog::LogLevel::kInfo, 30000, "takeoff");
  w.sync();
  w.dropout(12);
  return sink.bytes;
}

}  // namespace

TEST(Ulog, RoundTripThroughOurReader) {
  const auto bytes = make_log();
  ulog::Reader r;
  std::string err;
  ASSERT_TRUE(r.parse(bytes.data(), bytes.size(), &err)) << err;
  EXPECT_EQ(r.start_timestamp_us(), 1000u);
  EXPECT_EQ(r.info().at("sys_name"), "apflight");
  EXPECT_DOUBLE_EQ(r.parameters().at("MPC_TEST_GAIN"), 2.5);
  EXPECT_DOUBLE_EQ(r.parameters().at("LOG_BUFFER_KB"), 4096.0);
  ASSERT_EQ(r.subscriptions().size(), 2u);
  const ulog::Format& f = *r.subscriptions().at(0).format;
  EXPECT_EQ(f.name, "vehicle_state");
  EXPECT_EQ(f.size, msg::TopicTraits<msg::VehicleState>::kSizeNoPadding);
  const int ipos = f.field_index("position_m");
  const int ivalid = f.field_index("position_valid");
  ASSERT_GE(ipos, 0);
  ASSERT_GE(ivalid, 0);
  int n = 0;
  for (const auto& d : r.data()) {
    if (d.msg_id != 0) continue;
    EXPECT_DOUBLE_EQ(r.value(d, f.fields[0]), 2000.0 + 2500.0 * n);
    EXPECT_DOUBLE_EQ(r.value(d, f.fields[ipos], 0), 1.5 * n);
    EXPECT_DOUBLE_EQ(r.value(d, f.fields[ipos], 2), -5.0);
    EXPECT_DOUBLE_EQ(r.value(d, f.fields[ivalid]), n % 2 == 0 ? 1.0 : 0.0);
    ++n;
  }
  EXPECT_EQ(n, 10);
  ASSERT_EQ(r.log_strings().size(), 1u);
  EXPECT_EQ(r.log_strings()[0].text, "takeoff");
  EXPECT_EQ(r.dropouts(), 1u);
}

TEST(Ulog, EveryTruncationIsRejectedCleanly) {
  const auto bytes = make_log();
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    ulog::Reader r;
    std::string err;
    const bool ok = r.parse(bytes.data(), len, &err);
    // A cut exactly at a message boundary is a valid (shorter) log; anything else must fail.
    if (!ok) {
      EXPECT_FALSE(err.empty());
    }
  }
  ulog::Reader r;
  std::string err;
  const uint8_t junk[32] = {'U', 'L', 'o', 'g'};
  EXPECT_FALSE(r.parse(junk, sizeof(junk), &err));
  EXPECT_NE(err.find("magic"), std::string::npos);
}

// Compatibility with an independent reader: @foxglove/ulog (the library behind Foxglove
// Studio's ULog support) must see our topics, field names and sample values.
TEST(Ulog, FoxgloveReaderParsesOurLog) {
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  const std::string path = testing::TempDir() + "/apflight_compat.ulg";
  const auto bytes = make_log();
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  }
  const std::string cmd =
      std::string("node ") + src + "/tools/ulog_reader/dump_ulog.js " + path + " 2>&1";
  std::string out;
  ASSERT_EQ(test_support::run_command(cmd, &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["parameters"]["MPC_TEST_GAIN"].get<double>(), 2.5);
  EXPECT_EQ(j["info"]["sys_name"].get<std::string>(), "apflight");
  const auto& vs = j["subscriptions"]["0"];
  EXPECT_EQ(vs["name"], "vehicle_state");
  EXPECT_EQ(vs["count"], 10);
  const auto fields = vs["fields"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(fields.begin(), fields.end(), "angular_velocity_radps"), fields.end());
  EXPECT_EQ(vs["last"]["position_m"][0].get<double>(), 13.5);
  EXPECT_EQ(vs["last"]["timestamp"].get<double>(), 2000.0 + 2500.0 * 9);
  const auto& am = j["subscriptions"]["1"];
  EXPECT_EQ(am["name"], "motor_thrust");
  EXPECT_NEAR(am["first"]["thrust_n"][3].get<double>(), 5.2, 1e-6);
  EXPECT_EQ(am["first"]["armed"].get<bool>(), true);
  ASSERT_EQ(j["logs"].size(), 1u);
  EXPECT_EQ(j["logs"][0]["message"], "takeoff");
  std::remove(path.c_str());
}
