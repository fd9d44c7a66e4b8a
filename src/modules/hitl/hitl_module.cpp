// SPDX-License-Identifier: BSD-3-Clause
// hitl module: the board's sensor and motor I/O over the HITL link (apflight --hitl DEVICE or
// udp:HOST:PORT), standing in for the sensor drivers and the DShot output. Its reader thread
// (SCHED_FIFO above every work queue when permitted, as a driver's interrupt would be) turns
// HIL_SENSOR and HIL_GPS into sensor_imu, sensor_mag, sensor_baro and sensor_gnss; its work item
// on the rate_ctrl queue sends each dshot_frames as HIL_ACTUATOR_CONTROLS.
//
// Gaps: the IMU stream's pauses longer than HIL_GAP_MS are flagged (hitl_status, stderr) and
// while the newest sample is older than that (by its time of sampling, delivery included) no
// motor command leaves the board (it would be computed from stale samples): the ESCs' signal-loss
// timeout stops the motors. Past HIL_LOST_MS the stream is lost; the commander has by then switched
// to LAND (its estimate is older than 100 ms: "failsafe: estimator invalid") and lands and disarms
// once samples come back. docs/hitl.md.
//
// The rest of MAVLink on the link (a ground station's or the simulator's commands, missions,
// parameters; the board's telemetry) is the MAVLink module's: the reader hands every other
// frame to it on mavlink_frame and writes what it sends back, as a driver would for a protocol
// stack. With that module off (MAV_EN 0) this module sends the heartbeat that announces the
// board (a UDP simulator learns from it where the board is).
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "dshot/dshot_frame.hpp"
#include "hitl/hil_actuators.hpp"
#include "hitl/hil_budget.hpp"
#include "hitl/hil_link.hpp"
#include "hitl/hil_sensors.hpp"
#include "hitl/sample_gap_monitor.hpp"
#include "hitl/sensor_topics.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/mav_enums.hpp"
#include "mavlink/wait_readable.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"
#include "work_queue_status/thread_options.hpp"

namespace apflight::hitl_module {

namespace {
constexpr uint64_t kMaxWaitUs = 1000;
constexpr std::size_t kMaxReadBytes = 4096;  // per wake-up
constexpr uint64_t kHeartbeatPeriodUs = 1'000'000;
constexpr uint64_t kStatusPeriodUs = 200'000;
}  // namespace

class HitlModule final : public module::Module, public wq::WorkItem {
 public:
  HitlModule() : WorkItem("hitl_output", wq::QueueId::kRateCtrl) {}
  const char* name() const override { return "hitl"; }

  bool start(const module::StartContext& ctx) override {
    if (ctx.hitl_device == nullptr || ctx.hitl_device[0] == '\0') return true;  // not this run
    if (!configure(ctx.hitl_device)) return false;
    running_.store(true);
    reader_ = std::thread([this] { reader_main(); });
    return ScheduleOnPublish(bus::topic_storage<msg::DshotFrames>(), 0);
  }

  void stop() override {
    running_.store(false);
    if (reader_.joinable()) reader_.join();
    link_.close();
  }

  void print_status(std::FILE* out) const override {
    if (!link_.is_open()) return;
    const hitl::GapStats g = gap_stats_snapshot();
    std::fprintf(out,
                 "hitl: %llu frames in, %llu out, %u bad checksum, %u samples rejected; IMU "
                 "stream %s, %u gaps > %.0f ms (longest %.1f ms), %u losses > %.0f ms; %u motor "
                 "commands withheld, %llu send failures, %u MAVLink frames lost to a full "
                 "queue\n",
                 static_cast<unsigned long long>(frames_in_.load()),
                 static_cast<unsigned long long>(frames_out_.load()), bad_checksum_.load(),
                 rejected_.load(), hitl::to_string(static_cast<hitl::StreamState>(state_.load())),
                 g.gaps, gap_ms_, static_cast<double>(g.longest_gap_us) * 1e-3, g.losses, lost_ms_,
                 withheld_.load(), static_cast<unsigned long long>(send_failures_.load()),
                 to_link_sub_.lost_count());
  }

 private:
  bool configure(const char* device);
  void reader_main();
  void handle_frame(const mavlink::Frame& f, uint64_t now_us);
  void handle_sensor(const mavlink::HilSensor& m, uint64_t now_us);
  void handle_gnss(const mavlink::HilGps& m, uint64_t now_us);
  void forward_to_link();
  void watch_stream(uint64_t now_us);
  void publish_status(uint64_t now_us);
  hitl::GapStats gap_stats_snapshot() const;
  void Run() override;

  // Both threads send: the reader the heartbeat and the MAVLink module's frames, the work item
  // the motor commands.
  template <class SendFn>
  void send_locked(SendFn&& send_fn) {
    while (send_lock_.test_and_set(std::memory_order_acquire)) {
    }
    send_fn();  // a failure is counted in the link's statistics
    frames_out_.store(link_.stats().frames_out, std::memory_order_relaxed);
    send_failures_.store(link_.stats().send_failures, std::memory_order_relaxed);
    send_lock_.clear(std::memory_order_release);
  }
  template <class Message>
  void send(const Message& m) {
    send_locked([&] { link_.send(m); });
  }

  hitl::HilLink link_;
  std::thread reader_;
  std::atomic<bool> running_{false};
  std::atomic_flag send_lock_ = ATOMIC_FLAG_INIT;
  hitl::SampleGapMonitor gaps_{{}};
  hitl::Home home_{geo::LocalProjection(0.0, 0.0), 0.0};
  BoardClock clock_;
  double gap_ms_ = 0.0, lost_ms_ = 0.0;
  uint64_t gap_us_ = 0;
  float gnss_velocity_std_mps_ = 0.05f;
  uint64_t last_sim_imu_us_ = 0;
  uint64_t next_heartbeat_us_ = 0, next_status_us_ = 0;
  bool own_heartbeat_ = true;  // false while the MAVLink module announces the board
  hitl::StreamState reported_state_ = hitl::StreamState::kNoData;
  // Shared with the work item and print_status.
  // The newest IMU sample's time on the board's clock: its age includes the delivery, so a
  // sample that came late (a stalled link or simulator) is as stale as it is.
  std::atomic<uint64_t> last_imu_sample_us_{0};
  std::atomic<uint64_t> last_imu_sim_us_{0};  // its simulator time (echoed in the commands)
  std::atomic<uint8_t> state_{0};
  std::atomic<uint64_t> frames_in_{0}, frames_out_{0}, send_failures_{0};
  std::atomic<uint32_t> bad_checksum_{0}, rejected_{0}, withheld_{0};
  std::atomic<uint32_t> gaps_count_{0}, losses_count_{0};
  std::atomic<uint64_t> longest_gap_us_{0};
  bus::Publication<msg::SensorImu> imu_pub_{0};
  bus::Publication<msg::SensorMag> mag_pub_{0};
  bus::Publication<msg::SensorBaro> baro_pub_{0};
  bus::Publication<msg::SensorGnss> gnss_pub_{0};
  bus::Publication<msg::HitlStatus> status_pub_{0};
  bus::Publication<msg::MavlinkFrame> from_link_pub_{msg::MavlinkFrame::INSTANCE_FROM_LINK};
  bus::Subscription<msg::MavlinkFrame> to_link_sub_{msg::MavlinkFrame::INSTANCE_TO_LINK};
  bus::Subscription<msg::DshotFrames> frames_sub_{0};
  bus::Subscription<msg::CommanderStatus> commander_sub_{0};
};

// Opens the link, checks the budget at the board's rates; false (said on stderr) if it cannot.
bool HitlModule::configure(const char* device) {
  gap_ms_ = param::get(param::Id::HIL_GAP_MS);
  lost_ms_ = param::get(param::Id::HIL_LOST_MS);
  const hitl::GapMonitorConfig gc{static_cast<uint64_t>(gap_ms_ * 1e3),
                                  static_cast<uint64_t>(lost_ms_ * 1e3)};
  if (!gc.valid()) {
    std::fprintf(stderr, "hitl: HIL_LOST_MS (%.0f) must be longer than HIL_GAP_MS (%.0f)\n",
                 lost_ms_, gap_ms_);
    return false;
  }
  gaps_ = hitl::SampleGapMonitor(gc);
  gap_us_ = gc.gap_us;
  gnss_velocity_std_mps_ = static_cast<float>(param::get(param::Id::HIL_GPS_SACC));
  own_heartbeat_ = param::get_int(param::Id::MAV_EN) == 0;
  home_ = {geo::LocalProjection(param::get(param::Id::MAV_HOME_LAT),
                                param::get(param::Id::MAV_HOME_LON)),
           param::get(param::Id::MAV_HOME_ALT)};
  const int baud = param::get_int(param::Id::HIL_SER_BAUD);
  std::string err;
  if (!link_.open(device, hitl::LinkRole::kBoard, baud, &err)) {
    std::fprintf(stderr, "hitl: %s\n", err.c_str());
    return false;
  }
  if (!link_.is_udp()) {
    const double rate_hz = 1e6 / static_cast<double>(work_queue_status::inner_loop_period_us());
    hitl::HilRates rates{rate_hz, 10.0, rate_hz, {}};
    if (!own_heartbeat_) rates.telemetry_rates_hz = mavlink::configured_stream_rates_hz();
    const hitl::HilBudget b = hitl::hil_budget(rates, baud);
    std::fprintf(stderr,
                 "hitl: %s at %d baud: to the board %.0f, to the simulator %.0f of %.0f "
                 "bytes/s (%.0f %%)%s\n",
                 device, baud, b.to_board.needed_bytes_per_s, b.to_simulator.needed_bytes_per_s,
                 b.to_board.capacity_bytes_per_s, 100.0 * b.worst_load(),
                 b.fits() ? "" : ": OVER BUDGET, frames will be lost; raise HIL_SER_BAUD");
  }
  return true;
}

// The sensor "driver": above every work queue when the system permits it.
void HitlModule::reader_main() {
  if (!work_queue_status::raise_to_driver_priority())
    std::fprintf(stderr, "hitl: SCHED_FIFO refused for the link reader; normal priority\n");
  while (running_.load(std::memory_order_relaxed)) {
    const int fds[] = {link_.fd()};
    mavlink::wait_readable(fds, 1, static_cast<int64_t>(kMaxWaitUs));
    const uint64_t now = time::now_us();
    link_.poll(kMaxReadBytes, [&](const mavlink::Frame& f) { handle_frame(f, now); });
    frames_in_.store(link_.stats().frames_in, std::memory_order_relaxed);
    bad_checksum_.store(link_.parser_stats().bad_checksum, std::memory_order_relaxed);
    watch_stream(now);
    forward_to_link();
    if (own_heartbeat_ && now >= next_heartbeat_us_) {
      next_heartbeat_us_ = now + kHeartbeatPeriodUs;
      mavlink::Heartbeat hb{};
      hb.type = mavlink::kMavTypeVtolTailsitterQuadrotor;
      hb.autopilot = mavlink::kMavAutopilotGeneric;
      hb.mavlink_version = mavlink::kMavVersion;
      send(hb);  // also tells a UDP simulator where the board is
    }
    if (now >= next_status_us_) publish_status(now);
  }
}

void HitlModule::handle_frame(const mavlink::Frame& f, uint64_t now_us) {
  mavlink::HilSensor s{};
  mavlink::HilGps g{};
  if (f.decode_as(&s)) {
    handle_sensor(s, now_us);
  } else if (f.decode_as(&g)) {
    handle_gnss(g, now_us);
  } else {
    msg::MavlinkFrame out{};
    out.timestamp = now_us;
    out.size = static_cast<uint16_t>(mavlink::reencode_frame(f, out.bytes));
    if (out.size > 0) from_link_pub_.publish(out);
  }
}

// What the MAVLink module sends on this link, in its order.
void HitlModule::forward_to_link() {
  msg::MavlinkFrame f{};
  for (int i = 0; i < msg::TopicTraits<msg::MavlinkFrame>::kQueueLength && to_link_sub_.update(&f);
       ++i) {
    if (f.size == 0 || f.size > sizeof(f.bytes)) continue;
    send_locked([&] { link_.send_frame(f.bytes, f.size); });
  }
}

void HitlModule::handle_sensor(const mavlink::HilSensor& m, uint64_t now_us) {
  hitl::SensorReading r;
  if (!hitl::decode_sensor(m, &r)) rejected_.fetch_add(1, std::memory_order_relaxed);
  if (!r.has_imu && !r.has_mag && !r.has_baro) return;
  const uint64_t sample_us = clock_.on_sample(r.time_us, now_us);
  if (r.has_imu) {
    // The interval the simulator's clock says; the first sample, or one after a pause, gets the
    // nominal one (the estimator bounds it anyway).
    const uint64_t d = r.time_us - last_sim_imu_us_;
    const uint32_t dt_us = last_sim_imu_us_ != 0 && r.time_us > last_sim_imu_us_ && d <= gap_us_
                               ? static_cast<uint32_t>(d)
                               : static_cast<uint32_t>(work_queue_status::inner_loop_period_us());
    last_sim_imu_us_ = r.time_us;
    gaps_.on_sample(now_us);
    last_imu_sim_us_.store(r.time_us, std::memory_order_relaxed);
    last_imu_sample_us_.store(sample_us, std::memory_order_release);
    imu_pub_.publish(imu_topic(r, sample_us, now_us, dt_us));
  }
  if (r.has_mag) mag_pub_.publish(mag_topic(r, sample_us, now_us));
  if (r.has_baro) baro_pub_.publish(baro_topic(r, sample_us, now_us));
}

void HitlModule::handle_gnss(const mavlink::HilGps& m, uint64_t now_us) {
  hitl::GnssReading g;
  if (!hitl::decode_gnss(m, home_, &g)) {
    rejected_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const uint64_t sample_us = std::min(clock_.to_board(g.time_us), now_us);
  gnss_pub_.publish(gnss_topic(g, sample_us, now_us, gnss_velocity_std_mps_));
}

// Flags every change of the IMU stream's state, at once.
void HitlModule::watch_stream(uint64_t now_us) {
  bool became_lost = false;
  const hitl::StreamState s = gaps_.check(now_us, &became_lost);
  const hitl::GapStats& g = gaps_.stats();
  gaps_count_.store(g.gaps, std::memory_order_relaxed);
  losses_count_.store(g.losses, std::memory_order_relaxed);
  longest_gap_us_.store(g.longest_gap_us, std::memory_order_relaxed);
  state_.store(static_cast<uint8_t>(s), std::memory_order_relaxed);
  if (s == reported_state_) return;
  if (s == hitl::StreamState::kGap) {
    std::fprintf(stderr, "hitl: IMU stream gap (no sample for %.0f ms): motor commands held\n",
                 gap_ms_);
  } else if (s == hitl::StreamState::kLost) {
    std::fprintf(stderr, "hitl: IMU stream LOST (no sample for %.0f ms)\n", lost_ms_);
  } else if (s == hitl::StreamState::kFresh && reported_state_ != hitl::StreamState::kNoData) {
    std::fprintf(stderr, "hitl: IMU stream back after %.1f ms\n",
                 static_cast<double>(g.longest_gap_us) * 1e-3);
  }
  reported_state_ = s;
  publish_status(now_us);
}

void HitlModule::publish_status(uint64_t now_us) {
  next_status_us_ = now_us + kStatusPeriodUs;
  msg::HitlStatus st{};
  st.timestamp = now_us;
  st.longest_gap_us = longest_gap_us_.load(std::memory_order_relaxed);
  st.frames_in = frames_in_.load(std::memory_order_relaxed);
  st.frames_out = frames_out_.load(std::memory_order_relaxed);
  st.bad_checksum = bad_checksum_.load(std::memory_order_relaxed);
  st.rejected_samples = rejected_.load(std::memory_order_relaxed);
  st.gaps = gaps_count_.load(std::memory_order_relaxed);
  st.losses = losses_count_.load(std::memory_order_relaxed);
  st.commands_withheld = withheld_.load(std::memory_order_relaxed);
  st.stream_state = state_.load(std::memory_order_relaxed);
  status_pub_.publish(st);
}

hitl::GapStats HitlModule::gap_stats_snapshot() const {
  hitl::GapStats g;
  g.gaps = gaps_count_.load();
  g.losses = losses_count_.load();
  g.longest_gap_us = longest_gap_us_.load();
  return g;
}

// The DShot output's frames, as the ESCs would get them, unless the samples are stale.
void HitlModule::Run() {
  msg::DshotFrames f{};
  if (!frames_sub_.update(&f)) return;
  const uint64_t sample_us = last_imu_sample_us_.load(std::memory_order_acquire);
  if (sample_us == 0 || time::age_us(sample_us, time::now_us()) > gap_us_) {
    withheld_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::array<uint16_t, hitl::kNumMotors> values{};
  for (int i = 0; i < hitl::kNumMotors; ++i) {
    const auto d = dshot::decode_frame(f.frame[i]);
    values[i] = d ? d->value : dshot::kValueStop;  // a frame the ESC would refuse: stop
  }
  msg::CommanderStatus cs{};
  const bool armed = commander_sub_.copy(&cs) && cs.armed;
  send(hitl::encode_actuators(values, armed, last_imu_sim_us_.load(std::memory_order_relaxed)));
}

}  // namespace apflight::hitl_module

APFLIGHT_MODULE(hitl, apflight::hitl_module::HitlModule)
