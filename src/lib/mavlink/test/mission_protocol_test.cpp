// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mavlink/mav_enums.hpp"
#include "mavlink/mission_protocol.hpp"

using namespace apflight::mavlink;

namespace {

// Everything the protocol sends, in order.
struct Sent {
  enum Kind { kRequest, kAck, kCount, kItem } kind;
  MissionPartner to;
  int value;  // seq, result, count
};

class RecordingOutbox final : public MissionOutbox {
 public:
  void send_request(const MissionPartner& to, uint16_t seq) override {
    sent.push_back({Sent::kRequest, to, seq});
  }
  void send_ack(const MissionPartner& to, uint8_t result, uint8_t) override {
    sent.push_back({Sent::kAck, to, result});
  }
  void send_count(const MissionPartner& to, uint16_t count) override {
    sent.push_back({Sent::kCount, to, count});
  }
  void send_item(const MissionPartner& to, const MissionItemInt& item) override {
    sent.push_back({Sent::kItem, to, item.seq});
    items.push_back(item);
  }
  bool submit_plan(const char* yaml, bool) override {
    plans.emplace_back(yaml);
    return accept_submit;
  }
  void statustext(const char* text) override { texts.emplace_back(text); }
  const Sent& last() const { return sent.back(); }

  std::vector<Sent> sent;
  std::vector<MissionItemInt> items;
  std::vector<std::string> plans;
  std::vector<std::string> texts;
  bool accept_submit = true;
};

const MissionPartner kGcs{255, 190, 0};
const MissionPartner kOtherGcs{254, 190, 1};
const Home kHome{47.39, 8.54, 400.0};

MissionItemInt waypoint(uint16_t seq, double north_m) {
  MissionItemInt it;
  it.seq = seq;
  it.command = kCmdNavWaypoint;
  it.frame = kFrameGlobalRelativeAltInt;
  it.x = static_cast<int32_t>(std::lround((kHome.latitude_deg + north_m / 111195.0) * 1e7));
  it.y = static_cast<int32_t>(std::lround(kHome.longitude_deg * 1e7));
  it.z = 10;
  return it;
}

MissionCount count_of(uint16_t n) {
  MissionCount c;
  c.count = n;
  return c;
}

class MissionProtocolTest : public ::testing::Test {
 protected:
  MissionProtocolTest() { p.set_home(kHome); }
  // Uploads n waypoints 50 m apart, answering each request as it comes.
  void upload(int n) {
    p.on_count(count_of(static_cast<uint16_t>(n)), kGcs, now);
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(out.last().kind, Sent::kRequest);
      ASSERT_EQ(out.last().value, i);
      p.on_item(waypoint(static_cast<uint16_t>(i), 50.0 * (i + 1)), kGcs, now);
    }
  }
  RecordingOutbox out;
  MissionProtocol p{&out};
  uint64_t now = 1'000'000;
};

}  // namespace

TEST_F(MissionProtocolTest, UploadHandsTheRouteToThePlannerAndAcksItsVerdict) {
  upload(3);
  ASSERT_EQ(out.plans.size(), 1U);
  EXPECT_NE(out.plans[0].find("type: waypoints"), std::string::npos);
  EXPECT_TRUE(p.planning());
  EXPECT_EQ(out.last().kind, Sent::kRequest);  // no ACK before the planner's verdict
  p.on_plan_verdict(true, "accepted");
  EXPECT_EQ(out.last().kind, Sent::kAck);
  EXPECT_EQ(out.last().value, kMissionAccepted);
  EXPECT_EQ(out.last().to, kGcs);
  EXPECT_EQ(p.stored_count(), 3);
  EXPECT_TRUE(p.idle());
  // Download: the same items back.
  p.on_request_list(MissionRequestList{}, kOtherGcs, now);
  EXPECT_EQ(out.last().kind, Sent::kCount);
  EXPECT_EQ(out.last().value, 3);
  for (uint16_t i = 0; i < 3; ++i) {
    MissionRequestInt r;
    r.seq = i;
    p.on_request(r, kOtherGcs, now);
    EXPECT_EQ(out.items.back().x, waypoint(i, 50.0 * (i + 1)).x);
    EXPECT_EQ(out.items.back().target_system, kOtherGcs.system_id);
  }
  p.on_ack(MissionAck{}, kOtherGcs);
  EXPECT_TRUE(p.idle());
}

TEST_F(MissionProtocolTest, PlannerRefusalIsAnErrorWithTheReasonAndKeepsTheOldMission) {
  upload(2);
  p.on_plan_verdict(true, "accepted");
  upload(3);
  p.on_plan_verdict(false, "turn_too_tight at point 2");
  EXPECT_EQ(out.last().value, kMissionError);
  ASSERT_EQ(out.texts.size(), 1U);
  EXPECT_NE(out.texts[0].find("turn_too_tight at point 2"), std::string::npos);
  EXPECT_EQ(p.stored_count(), 2);
  EXPECT_EQ(p.stats().uploads_refused, 1U);
}

TEST_F(MissionProtocolTest, ConversionRefusalNeverReachesThePlanner) {
  p.on_count(count_of(2), kGcs, now);
  p.on_item(waypoint(0, 50), kGcs, now);
  MissionItemInt circle = waypoint(1, 100);
  circle.command = 18;  // NAV_LOITER_TURNS
  p.on_item(circle, kGcs, now);
  EXPECT_TRUE(out.plans.empty());
  EXPECT_EQ(out.last().value, kMissionUnsupported);
  ASSERT_EQ(out.texts.size(), 1U);
  EXPECT_NE(out.texts[0].find("item 1"), std::string::npos);
}

TEST_F(MissionProtocolTest, MissingItemIsRequestedAgainThenTheUploadIsCancelled) {
  p.on_count(count_of(2), kGcs, now);
  p.on_item(waypoint(0, 50), kGcs, now);
  const std::size_t requests_before = out.sent.size();
  now += MissionProtocol::kRetryTimeoutUs - 1;
  p.tick(now);
  EXPECT_EQ(out.sent.size(), requests_before);  // not yet
  for (int i = 0; i < MissionProtocol::kMaxRetries; ++i) {
    now += MissionProtocol::kRetryTimeoutUs;
    p.tick(now);
    EXPECT_EQ(out.last().kind, Sent::kRequest);
    EXPECT_EQ(out.last().value, 1);
  }
  now += MissionProtocol::kRetryTimeoutUs;
  p.tick(now);
  EXPECT_EQ(out.last().kind, Sent::kAck);
  EXPECT_EQ(out.last().value, kMissionOperationCancelled);
  EXPECT_TRUE(p.idle());
  EXPECT_EQ(p.stats().timeouts, 1U);
  // A retry that answers in time continues the upload.
  p.on_count(count_of(2), kGcs, now);
  p.on_item(waypoint(0, 50), kGcs, now);
  now += MissionProtocol::kRetryTimeoutUs;
  p.tick(now);
  p.on_item(waypoint(1, 100), kGcs, now);
  EXPECT_TRUE(p.planning());
}

TEST_F(MissionProtocolTest, SecondGroundStationIsDeniedWhileATransactionRuns) {
  p.on_count(count_of(2), kGcs, now);
  p.on_count(count_of(1), kOtherGcs, now);
  EXPECT_EQ(out.last().value, kMissionDenied);
  EXPECT_EQ(out.last().to, kOtherGcs);
  p.on_request_list(MissionRequestList{}, kOtherGcs, now);
  p.on_clear_all(MissionClearAll{}, kOtherGcs);
  EXPECT_EQ(p.stats().denied, 3U);
  p.on_item(waypoint(0, 50), kGcs, now);
  p.on_item(waypoint(1, 100), kGcs, now);
  p.on_count(count_of(1), kGcs, now);  // even its own partner waits for the verdict
  EXPECT_EQ(out.last().value, kMissionDenied);
  p.on_plan_verdict(true, "accepted");
  p.on_count(count_of(1), kOtherGcs, now);
  EXPECT_EQ(out.last().kind, Sent::kRequest);
  EXPECT_EQ(out.last().to, kOtherGcs);
}

TEST_F(MissionProtocolTest, OutOfSequenceAndStrayMessagesAreCountedNotFollowed) {
  p.on_item(waypoint(0, 50), kGcs, now);  // no upload open
  EXPECT_EQ(p.stats().malformed, 1U);
  EXPECT_TRUE(out.sent.empty());
  p.on_count(count_of(3), kGcs, now);
  p.on_item(waypoint(2, 150), kGcs, now);  // skipped ahead
  EXPECT_EQ(p.stats().malformed, 2U);
  EXPECT_EQ(out.last().kind, Sent::kRequest);
  EXPECT_EQ(out.last().value, 0);
  MissionRequestInt r;
  r.seq = 0;
  p.on_request(r, kGcs, now);  // a download request during an upload
  EXPECT_EQ(p.stats().malformed, 3U);
}

TEST_F(MissionProtocolTest, LostFinalAckIsSentAgainOnTheRepeatedLastItem) {
  upload(2);
  p.on_item(waypoint(1, 100), kGcs, now);  // during the plan: ignored
  EXPECT_EQ(out.last().kind, Sent::kRequest);
  p.on_plan_verdict(true, "accepted");
  const std::size_t n = out.sent.size();
  p.on_item(waypoint(1, 100), kGcs, now);
  ASSERT_EQ(out.sent.size(), n + 1);
  EXPECT_EQ(out.last().value, kMissionAccepted);
  EXPECT_EQ(out.plans.size(), 1U);
}

TEST_F(MissionProtocolTest, PlannerSilenceClearAllEmptyAndOversizedUploads) {
  upload(1);
  now += MissionProtocol::kPlanTimeoutUs;
  p.tick(now);
  EXPECT_EQ(out.last().value, kMissionError);
  p.on_plan_verdict(true, "accepted");  // too late: no second ACK, nothing stored
  EXPECT_EQ(p.stored_count(), 0);
  upload(1);
  p.on_plan_verdict(true, "accepted");
  p.on_clear_all(MissionClearAll{}, kGcs);
  EXPECT_EQ(out.last().value, kMissionAccepted);
  EXPECT_EQ(p.stored_count(), 0);
  p.on_count(count_of(MissionProtocol::kMaxItems + 1), kGcs, now);
  EXPECT_EQ(out.last().value, kMissionNoSpace);
  MissionCount fence = count_of(3);
  fence.mission_type = 1;
  p.on_count(fence, kGcs, now);
  EXPECT_EQ(out.last().value, kMissionUnsupported);
  out.accept_submit = false;
  upload(1);
  EXPECT_EQ(out.last().value, kMissionError);
  EXPECT_TRUE(p.idle());
}

TEST_F(MissionProtocolTest, DownloadOfAnUnknownItemAndADownloadAbandoned) {
  upload(1);
  p.on_plan_verdict(true, "accepted");
  p.on_request_list(MissionRequestList{}, kGcs, now);
  MissionRequestInt r;
  r.seq = 5;
  p.on_request(r, kGcs, now);
  EXPECT_EQ(out.last().value, kMissionInvalidSequence);
  EXPECT_TRUE(p.idle());
  p.on_request_list(MissionRequestList{}, kGcs, now);
  EXPECT_FALSE(p.idle());
  now += MissionProtocol::kDownloadTimeoutUs;
  p.tick(now);
  EXPECT_TRUE(p.idle());
}
