// SPDX-License-Identifier: BSD-3-Clause
// The ground station's upload against the vehicle's side of the mission protocol, every message
// through a real frame (encoded, parsed) in each direction.
#include "mavlink/mission_upload.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <vector>

#include "mavlink/mission_protocol.hpp"
#include "mavlink/parser.hpp"

using namespace apflight::mavlink;

namespace {

const Home kHome{47.39, 8.54, 400.0};

// Frames as they would cross a link (drop_next loses the next one).
class Wire {
 public:
  template <class Message>
  void send(const Message& m, Sender& from) {
    uint8_t bytes[kMaxFrameBytes];
    const std::size_t n = encode_message(m, from, nullptr, bytes);
    if (drop_next) {
      drop_next = false;
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (parser_.push(bytes[i])) frames.push_back(parser_.frame());
    }
  }
  std::deque<Frame> frames;
  bool drop_next = false;

 private:
  Parser parser_;
};

// The vehicle: MissionProtocol with an outbox onto the wire to the ground station.
class Vehicle final : public MissionOutbox {
 public:
  explicit Vehicle(Wire* to_gcs) : to_gcs_(to_gcs) { protocol.set_home(kHome); }
  void send_request(const MissionPartner& to, uint16_t seq) override {
    MissionRequestInt r{};
    r.seq = seq;
    r.target_system = to.system_id;
    to_gcs_->send(r, sender_);
  }
  void send_ack(const MissionPartner& to, uint8_t result, uint8_t type) override {
    MissionAck a{};
    a.type = result;
    a.mission_type = type;
    a.target_system = to.system_id;
    to_gcs_->send(a, sender_);
  }
  void send_count(const MissionPartner&, uint16_t) override {}
  void send_item(const MissionPartner&, const MissionItemInt&) override {}
  bool submit_plan(const char*, bool) override {
    ++plans;
    return true;
  }
  void statustext(const char*) override {}
  // A frame from the ground station.
  void receive(const Frame& f, uint64_t now_us) {
    const MissionPartner from{f.system_id, f.component_id, 0};
    MissionCount c{};
    MissionItemInt it{};
    if (f.decode_as(&c)) protocol.on_count(c, from, now_us);
    if (f.decode_as(&it)) protocol.on_item(it, from, now_us);
  }
  MissionProtocol protocol{this};
  int plans = 0;

 private:
  Wire* to_gcs_;
  Sender sender_{1, 1, 0};
};

std::vector<MissionItemInt> route(int points) {
  std::vector<MissionItemInt> items;
  for (int i = 0; i < points; ++i) {
    MissionItemInt it{};
    it.command = kCmdNavWaypoint;
    it.frame = kFrameGlobalRelativeAltInt;
    it.x =
        static_cast<int32_t>(std::lround((kHome.latitude_deg + 50.0 * (i + 1) / 111195.0) * 1e7));
    it.y = static_cast<int32_t>(std::lround(kHome.longitude_deg * 1e7));
    it.z = 10.0F;
    items.push_back(it);
  }
  return items;
}

class MissionUploadTest : public ::testing::Test {
 protected:
  // Moves frames both ways and the clocks on by step_us until nothing is left to say.
  void run(uint64_t until_us, uint64_t step_us = 10'000) {
    for (; now < until_us && !upload.done(); now += step_us) {
      while (!to_vehicle.frames.empty()) {
        vehicle.receive(to_vehicle.frames.front(), now);
        to_vehicle.frames.pop_front();
      }
      while (!to_gcs.frames.empty()) {
        upload.on_frame(to_gcs.frames.front(), now, send);
        to_gcs.frames.pop_front();
      }
      if (vehicle.plans > answered) {
        ++answered;
        vehicle.protocol.on_plan_verdict(accept_plan, accept_plan ? "" : "a turn too tight");
      }
      vehicle.protocol.tick(now);
      upload.tick(now, send);
    }
  }
  Wire to_vehicle, to_gcs;
  Vehicle vehicle{&to_gcs};
  MissionUpload upload;
  Sender gcs{255, 190, 0};
  uint64_t now = 1'000'000;
  int answered = 0;
  bool accept_plan = true;
  struct Send {
    MissionUploadTest* t;
    template <class Message>
    void operator()(const Message& m) const {
      t->to_vehicle.send(m, t->gcs);
    }
  } send{this};
};

}  // namespace

TEST_F(MissionUploadTest, EveryItemAskedForIsSentAndTheVerdictEndsIt) {
  const std::vector<MissionItemInt> items = route(3);
  ASSERT_TRUE(upload.start(items.data(), items.size(), 1, 1, now, send));
  run(now + 5'000'000);
  EXPECT_EQ(upload.state(), MissionUpload::State::kAccepted);
  EXPECT_EQ(vehicle.plans, 1);
  ASSERT_EQ(vehicle.protocol.stored_count(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(vehicle.protocol.stored_item(i).x, items[static_cast<std::size_t>(i)].x);
    EXPECT_EQ(vehicle.protocol.stored_item(i).seq, i);
  }
}

TEST_F(MissionUploadTest, ALostCountIsSentAgainAndARefusalCarriesTheResult) {
  const std::vector<MissionItemInt> items = route(2);
  to_vehicle.drop_next = true;
  accept_plan = false;
  ASSERT_TRUE(upload.start(items.data(), items.size(), 1, 1, now, send));
  run(now + 900'000);
  EXPECT_EQ(upload.state(), MissionUpload::State::kSending);  // not yet repeated
  EXPECT_EQ(vehicle.plans, 0);
  run(now + 5'000'000);
  EXPECT_EQ(vehicle.plans, 1);
  EXPECT_EQ(upload.state(), MissionUpload::State::kRefused);
  EXPECT_NE(upload.result(), kMissionAccepted);
}

TEST_F(MissionUploadTest, ASilentVehicleTimesOutAndBadUploadsNeverStart) {
  const std::vector<MissionItemInt> items = route(2);
  ASSERT_TRUE(upload.start(items.data(), items.size(), 7, 1, now, send));  // nobody is system 7
  int counts_sent = 0;
  for (; now < 20'000'000 && !upload.done(); now += 10'000) {
    counts_sent += static_cast<int>(to_vehicle.frames.size());
    to_vehicle.frames.clear();
    upload.tick(now, send);
  }
  EXPECT_EQ(upload.state(), MissionUpload::State::kTimedOut);
  EXPECT_EQ(counts_sent, 1 + MissionUpload::kMaxRetries);
  MissionUpload fresh;
  EXPECT_FALSE(fresh.start(items.data(), 0, 1, 1, now, send));
  std::vector<MissionItemInt> too_many(MissionProtocol::kMaxItems + 1);
  EXPECT_FALSE(fresh.start(too_many.data(), too_many.size(), 1, 1, now, send));
  EXPECT_EQ(fresh.state(), MissionUpload::State::kIdle);
}
