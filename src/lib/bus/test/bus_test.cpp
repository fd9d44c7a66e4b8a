// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"

using apflight::bus::Publication;
using apflight::bus::PublishListener;
using apflight::bus::Subscription;
using apflight::bus::topic_storage;
using apflight::msg::BusTestLarge;
using apflight::msg::BusTestSmall;

namespace {

template <class M>
uint32_t checksum(const M& m) {
  uint32_t c = static_cast<uint32_t>(m.sequence) ^ static_cast<uint32_t>(m.sequence >> 32);
  for (uint32_t d : m.data) c = (c * 16777619u) ^ d;
  return c;
}

template <class M>
M make(uint64_t seq) {
  M m{};
  m.timestamp = seq * 10;
  m.sequence = seq;
  for (std::size_t i = 0; i < std::size(m.data); ++i)
    m.data[i] = static_cast<uint32_t>(seq * 2654435761u + i);
  m.checksum = checksum(m);
  return m;
}

}  // namespace

TEST(Bus, MessageSizesMatchTheBenchmarkNames) {
  EXPECT_EQ(sizeof(BusTestSmall), 64u);
  EXPECT_EQ(sizeof(BusTestLarge), 1024u);
}

TEST(Bus, TopicTableIsConsistent) {
  using namespace apflight::msg;
  for (int i = 0; i < kTopicCount; ++i) {
    const TopicMeta& m = kTopicMeta[i];
    EXPECT_GE(m.size_bytes, m.size_no_padding) << m.name;
    EXPECT_EQ(topic_buffer(static_cast<TopicId>(i)).size_bytes(), m.size_bytes) << m.name;
    TopicId id{};
    ASSERT_TRUE(find_topic(m.name, &id));
    EXPECT_EQ(static_cast<int>(id), i);
    EXPECT_NE(std::strstr(m.ulog_format, "uint64_t timestamp;"), nullptr) << m.name;
  }
  TopicId id{};
  EXPECT_FALSE(find_topic("no_such_topic", &id));
}

TEST(Bus, LatestValueSemanticsForQueueLengthOne) {
  Publication<BusTestLarge> pub(1);  // instance 1: keep instance 0 for the stress test
  Subscription<BusTestLarge> sub(1);
  BusTestLarge m{};
  EXPECT_FALSE(sub.updated());
  EXPECT_FALSE(sub.update(&m));
  pub.publish(make<BusTestLarge>(1));
  pub.publish(make<BusTestLarge>(2));
  EXPECT_TRUE(sub.updated());
  ASSERT_TRUE(sub.update(&m));
  EXPECT_EQ(m.sequence, 2u);  // queue of one: newest only
  EXPECT_EQ(sub.lost_count(), 1u);
  EXPECT_FALSE(sub.updated());
  ASSERT_TRUE(sub.copy(&m));  // copy always returns the newest
  EXPECT_EQ(m.sequence, 2u);
}

TEST(Bus, QueuedTopicDeliversInOrderAndCountsLosses) {
  Publication<BusTestSmall> pub(0);
  Subscription<BusTestSmall> sub(0);
  BusTestSmall m{};
  sub.copy(&m);  // skip whatever earlier tests left
  const uint64_t base = topic_storage<BusTestSmall>().generation(0);
  for (uint64_t i = 1; i <= 3; ++i) pub.publish(make<BusTestSmall>(base + i));
  for (uint64_t i = 1; i <= 3; ++i) {
    ASSERT_TRUE(sub.update(&m));
    EXPECT_EQ(m.sequence, base + i);
  }
  EXPECT_FALSE(sub.update(&m));
  // overflow a queue of 4 with 10 messages: the 4 newest arrive, 6 are counted lost
  const uint32_t lost_before = sub.lost_count();
  for (uint64_t i = 4; i <= 13; ++i) pub.publish(make<BusTestSmall>(base + i));
  uint64_t expect = base + 10;
  while (sub.update(&m)) EXPECT_EQ(m.sequence, expect++);
  EXPECT_EQ(expect, base + 14);
  EXPECT_EQ(sub.lost_count() - lost_before, 6u);
}

TEST(Bus, MultiInstancePublishersClaimDistinctInstances) {
  auto& buf = topic_storage<apflight::msg::SensorImu>();
  Publication<apflight::msg::SensorImu> a, b, c;
  apflight::msg::SensorImu m{};
  EXPECT_TRUE(a.publish(m));
  EXPECT_TRUE(b.publish(m));
  EXPECT_NE(a.instance(), b.instance());
  EXPECT_FALSE(c.publish(m));  // only two instances exist
  EXPECT_EQ(c.failed_count(), 1u);
  EXPECT_EQ(buf.advertised_count(), 2);
}

TEST(Bus, ListenersAreNotifiedOnPublish) {
  struct Counter final : PublishListener {
    int n = 0;
    void on_publish() override { ++n; }
  } counter;
  auto& buf = topic_storage<apflight::msg::ParameterUpdate>();
  ASSERT_TRUE(buf.add_listener(0, &counter));
  Publication<apflight::msg::ParameterUpdate> pub(0);
  pub.publish({});
  pub.publish({});
  EXPECT_EQ(counter.n, 2);
  buf.remove_listener(0, &counter);
  pub.publish({});
  EXPECT_EQ(counter.n, 2);
}

// One writer, one reader on another thread: every copy the reader gets must be a message the
// writer published whole (checksum matches), for both sizes. Bounded by count, not time.
template <class M>
void stress(int instance) {
  constexpr uint64_t kMessages = 200000;
  std::atomic<bool> done{false};
  Subscription<M> sub(instance);
  M m{};
  sub.copy(&m);  // start from whatever earlier tests published
  std::thread writer([&] {
    Publication<M> pub(instance);
    for (uint64_t i = 1; i <= kMessages; ++i) pub.publish(make<M>(i));
    done.store(true);
  });
  uint64_t reads = 0, torn = 0, last = 0, out_of_order = 0;
  while (!done.load() || sub.updated()) {
    if (sub.update(&m)) {
      ++reads;
      if (m.checksum != checksum(m)) ++torn;
      if (m.sequence < last) ++out_of_order;
      last = m.sequence;
    }
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_GT(reads, 0u);
}

TEST(Bus, NoTornReadsSmallQueued) {
  stress<BusTestSmall>(0);
}
TEST(Bus, NoTornReadsLarge) {
  stress<BusTestLarge>(0);
}

// Two writers on one instance of a shared-writer topic, a reader beside them: the writes
// serialise, so every message read is whole and none is lost to a race on the generation
// (without the lock both writers fill the same slot and count the same generation).
TEST(Bus, SharedWritersOnOneInstanceNeverTearAMessage) {
  struct Big {
    uint64_t writer;
    uint64_t words[512];  // 4 KiB: a copy long enough for two writers to overlap
  };
  static apflight::bus::TopicBuffer<Big, 1, 1, true> buf;
  ASSERT_TRUE(buf.shared_writers());
  constexpr int kPerWriter = 200000;
  std::atomic<int> started{0}, finished{0};
  auto write = [&](uint64_t id) {
    Big m{};
    m.writer = id;
    for (uint64_t& w : m.words) w = id;
    started.fetch_add(1);
    while (started.load() < 2) {
    }
    for (int i = 0; i < kPerWriter; ++i) buf.publish(0, &m);
    finished.fetch_add(1);
  };
  std::thread a(write, 1), b(write, 2);
  uint64_t reads = 0, torn = 0;
  Big m{};
  while (finished.load() < 2) {
    if (buf.copy_latest(0, &m) == 0) continue;
    ++reads;
    for (uint64_t w : m.words) torn += w != m.writer ? 1 : 0;
  }
  a.join();
  b.join();
  EXPECT_EQ(buf.generation(0), 2u * kPerWriter);
  EXPECT_EQ(torn, 0u);
  EXPECT_GT(reads, 0u);
  EXPECT_TRUE(apflight::bus::topic_storage<apflight::msg::Trajectory>().shared_writers());
  EXPECT_FALSE(apflight::bus::topic_storage<apflight::msg::VehicleState>().shared_writers());
}
