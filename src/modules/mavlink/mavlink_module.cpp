// SPDX-License-Identifier: BSD-3-Clause
// mavlink module: the MAVLink 2 link to ground stations (QGroundControl, MAVSDK, pymavlink)
// over UDP and, for a telemetry radio, a serial device (both at once when both are set up).
// Telemetry streams at their MAV_RATE_* rates, commands onto vehicle_command (their COMMAND_ACK
// from the commander's vehicle_command_ack), the PARAM protocol over the whole parameter table,
// STATUSTEXT for every log message and refused command. A ground station's HEARTBEAT is an offboard
// link heartbeat, the same one the DDS link gives the commander. The mission protocol
// (MissionProtocol), return to launch and reposition go to the onboard planner as
// mission_request on this link's own instance and are answered from its mission_ack.
//
// It runs in its own normal-priority thread and touches the control loops only through the
// lock-free bus. Inbound work per cycle is bounded (kMaxDatagramsPerCycle) and commands enter
// the bus at most MAV_CMD_RATE per second, so a flood costs this thread, not the vehicle.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "apflight/msg/topics.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "mavlink/commands.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/link_budget.hpp"
#include "mavlink/mav_enums.hpp"
#include "mavlink/mission_progress.hpp"
#include "mavlink/mission_protocol.hpp"
#include "mavlink/param_protocol.hpp"
#include "mavlink/parser.hpp"
#include "mavlink/pending_commands.hpp"
#include "mavlink/serial_port.hpp"
#include "mavlink/stream_schedule.hpp"
#include "mavlink/udp_socket.hpp"
#include "mavlink/vehicle_view.hpp"
#include "mavlink/wait_readable.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "trajectory_msg/mission_text.hpp"

namespace apflight::mavlink_module {

namespace mav = mavlink;
using msg::VehicleCommand;

namespace {

constexpr int kMaxDatagramsPerCycle = 64;
constexpr uint64_t kMaxWaitUs = 1000;
constexpr uint64_t kAckTimeoutUs = 1'000'000;  // no answer from the commander: failed
// A plan (return, goto) not answered by then gets MAV_RESULT_IN_PROGRESS, then the verdict
// within kPlanTimeoutUs (or FAILED).
constexpr uint64_t kInProgressAfterUs = 250'000;
constexpr uint64_t kPlanTimeoutUs = mav::MissionProtocol::kPlanTimeoutUs;
constexpr uint64_t kLinkHeartbeatPeriodUs = 200'000;  // GCS heartbeats forwarded at most 5 Hz
constexpr int kParamsPerCycle = 8;                    // PARAM_VALUEs of a list per cycle
constexpr uint32_t kSequenceBase = 0x80000000u;       // vehicle_command sequences of this link
constexpr uint8_t kSeverityWarning = 4;
// The peer indices of the serial link and the HITL link (UDP peers are 0 ..
// PeerTable::kMaxPeers - 1).
constexpr int kSerialPeer = mav::PeerTable::kMaxPeers;
constexpr int kHitlPeer = kSerialPeer + 1;
constexpr int kMaxHitlFramesPerCycle = msg::TopicTraits<msg::MavlinkFrame>::kQueueLength;
constexpr std::size_t kSerialReadBytes = 256;  // per cycle: 57600 baud brings ~6 bytes a ms

uint64_t wall_us() {
  return time::wall_ns() / 1000;
}

uint16_t vehicle_command_of(mav::Action a) {
  switch (a) {
    case mav::Action::kArm: return VehicleCommand::CMD_ARM;
    case mav::Action::kDisarm: return VehicleCommand::CMD_DISARM;
    case mav::Action::kTakeoff: return VehicleCommand::CMD_TAKEOFF;
    case mav::Action::kLand: return VehicleCommand::CMD_LAND;
    case mav::Action::kHold: return VehicleCommand::CMD_HOLD;
    case mav::Action::kMissionStart: return VehicleCommand::CMD_MISSION_START;
    case mav::Action::kReturn: return VehicleCommand::CMD_RETURN;  // sent as mission_request
    case mav::Action::kGoto: return VehicleCommand::CMD_GOTO;
  }
  return VehicleCommand::CMD_HOLD;
}

}  // namespace

class MavlinkModule final : public module::Module, private mav::MissionOutbox {
 public:
  const char* name() const override { return "mavlink"; }

  bool start(const module::StartContext& ctx) override {
    if (param::get_int(param::Id::MAV_EN) == 0) return true;
    sender_.system_id = static_cast<uint8_t>(param::get_int(param::Id::MAV_SYS_ID));
    sender_.component_id = static_cast<uint8_t>(param::get_int(param::Id::MAV_COMP_ID));
    peers_ = mav::PeerTable(mav::UdpEndpoint::from_bytes(
        static_cast<uint8_t>(param::get_int(param::Id::MAV_GCS_IP0)),
        static_cast<uint8_t>(param::get_int(param::Id::MAV_GCS_IP1)),
        static_cast<uint8_t>(param::get_int(param::Id::MAV_GCS_IP2)),
        static_cast<uint8_t>(param::get_int(param::Id::MAV_GCS_IP3)),
        static_cast<uint16_t>(param::get_int(param::Id::MAV_GCS_PORT))));
    std::string err;
    // Without a link the vehicle flies as without a radio: said, not fatal.
    if (!socket_.open(static_cast<uint16_t>(param::get_int(param::Id::MAV_UDP_PORT)), &err))
      std::fprintf(stderr, "mavlink: %s; the UDP link is off\n", err.c_str());
    const char* device = ctx.mavlink_serial_device;
    if (device != nullptr && device[0] != '\0') {
      if (serial_.open(device, param::get_int(param::Id::MAV_SER_BAUD), &err)) {
        check_serial_budget(device);
      } else {
        std::fprintf(stderr, "mavlink: %s; the serial link is off\n", err.c_str());
      }
    }
    // On a HITL board the link's driver (hitl module) hands this module the link's MAVLink.
    hitl_ = ctx.hitl_device != nullptr && ctx.hitl_device[0] != '\0';
    if (!socket_.is_open() && !serial_.is_open() && !hitl_) return true;
    read_params(wall_us());
    running_.store(true);
    thread_ = std::thread([this] { thread_main(); });
    return true;
  }

  void stop() override {
    running_.store(false);
    if (thread_.joinable()) thread_.join();
    socket_.close();
    serial_.close();
  }

  void print_status(std::FILE* out) const override {
    const mav::ParserStats s = parser_stats();
    std::fprintf(out,
                 "mavlink: UDP %s, serial %s, HITL link %s, %u frames in, %u dropped (%u checksum, "
                 "%u unknown, %u truncated), %u wrong target, %u rate-limited, %u out, %u send "
                 "failures, %u HITL link frames lost to a full queue\n",
                 socket_.is_open() ? "on" : "off", serial_.is_open() ? "on" : "off",
                 hitl_ ? "on" : "off", s.frames, s.dropped(), s.bad_checksum, s.unknown_message,
                 s.truncated, wrong_target_, rate_limited_, frames_out_, send_failures_,
                 hitl_in_sub_.lost_count());
    const mav::MissionProtocolStats& m = mission_.stats();
    std::fprintf(out,
                 "mavlink missions: %u accepted, %u refused, %u denied, %u timed out, %u "
                 "malformed messages\n",
                 m.uploads_accepted, m.uploads_refused, m.denied, m.timeouts, m.malformed);
  }

 private:
  void thread_main() {
    while (running_.load(std::memory_order_relaxed)) {
      const uint64_t now = wall_us();
      if (param::change_count() != param_changes_seen_) read_params(now);
      receive(now);
      relay_acks(now);
      relay_mission_acks(now);
      mission_.tick(now);
      forward_log_messages();
      send_telemetry(now);
      continue_param_list();
      const int fds[] = {socket_.fd(), serial_.fd()};
      mav::wait_readable(fds, 2,
                         static_cast<int64_t>(std::min(kMaxWaitUs, schedule_.wait_us(now))));
    }
  }

  void read_params(uint64_t now) {
    param_changes_seen_ = param::change_count();
    home_ = {param::get(param::Id::MAV_HOME_LAT), param::get(param::Id::MAV_HOME_LON),
             param::get(param::Id::MAV_HOME_ALT)};
    command_rate_hz_ = param::get(param::Id::MAV_CMD_RATE);
    mission_.set_home(home_);
    const std::array<double, mav::StreamSchedule::kCount> rates = mav::configured_stream_rates_hz();
    for (int i = 0; i < mav::StreamSchedule::kCount; ++i)
      schedule_.set_rate(static_cast<mav::Stream>(i), rates[static_cast<std::size_t>(i)], now);
  }

  // A radio at a baud rate below what the streams need drops frames at random: say so at once.
  void check_serial_budget(const char* device) {
    const int baud = param::get_int(param::Id::MAV_SER_BAUD);
    const mav::LinkBudget b = mav::link_budget(mav::configured_stream_rates_hz(), baud);
    if (b.fits()) {
      std::fprintf(stderr,
                   "mavlink: serial %s at %d baud, telemetry %.0f of %.0f bytes/s (%.0f %%)\n",
                   device, baud, b.needed_bytes_per_s, b.capacity_bytes_per_s, 100.0 * b.load());
      return;
    }
    std::fprintf(stderr,
                 "mavlink: WARNING: serial %s at %d baud carries %.0f bytes/s, the telemetry "
                 "streams need %.0f (%.0f %%): frames will be lost; lower MAV_RATE_* or raise "
                 "MAV_SER_BAUD\n",
                 device, baud, b.capacity_bytes_per_s, b.needed_bytes_per_s, 100.0 * b.load());
  }

  // ---- sending
  void count_sent(bool sent) {
    if (sent) {
      ++frames_out_;
    } else {
      ++send_failures_;
    }
  }

  // To the HITL link's driver, which writes it in order with its own frames.
  bool send_on_hitl(const uint8_t* frame, std::size_t n) {
    msg::MavlinkFrame out{};
    out.timestamp = time::now_us();
    out.size = static_cast<uint16_t>(n);
    std::memcpy(out.bytes, frame, n);
    return hitl_pub_.publish(out);
  }

  // To one peer: a UDP ground station (its PeerTable index), the serial link (kSerialPeer) or
  // the HITL link (kHitlPeer).
  template <class Message>
  void send_to(const Message& m, int peer) {
    uint8_t frame[mav::kMaxFrameBytes];
    const std::size_t n = mav::encode_message(m, sender_, nullptr, frame);
    count_sent(peer == kSerialPeer ? serial_.write(frame, n)
               : peer == kHitlPeer ? send_on_hitl(frame, n)
                                   : socket_.send(peers_.endpoint(peer), frame, n));
  }

  // To the default ground station, every one heard recently and the serial link (one frame,
  // one sequence number).
  template <class Message>
  void broadcast(const Message& m, uint64_t now) {
    uint8_t frame[mav::kMaxFrameBytes];
    const std::size_t n = mav::encode_message(m, sender_, nullptr, frame);
    if (socket_.is_open()) {
      peers_.for_each(now,
                      [&](const mav::UdpEndpoint& to) { count_sent(socket_.send(to, frame, n)); });
    }
    if (serial_.is_open()) count_sent(serial_.write(frame, n));
    if (hitl_) count_sent(send_on_hitl(frame, n));
  }

  // All links' parser counts.
  mav::ParserStats parser_stats() const {
    mav::ParserStats t = parser_.stats();
    for (const mav::Parser* p : {&serial_parser_, &hitl_parser_}) {
      const mav::ParserStats& s = p->stats();
      t.frames += s.frames;
      t.bad_checksum += s.bad_checksum;
      t.unknown_message += s.unknown_message;
      t.truncated += s.truncated;
      t.bad_signature += s.bad_signature;
      t.unsigned_frame += s.unsigned_frame;
      t.skipped_bytes += s.skipped_bytes;
    }
    return t;
  }

  void send_telemetry(uint64_t now) {
    mav::VehicleView v;
    view_.read(time::now_us(), &v);
    v.home = home_;
    const mav::ParserStats s = parser_stats();
    const uint32_t dropped = s.dropped() + wrong_target_;
    const uint32_t total = s.frames + dropped;
    v.comm_errors = static_cast<uint16_t>(std::min<uint32_t>(dropped, 65535));
    v.comm_drop_rate_centipercent =
        total > 0 ? static_cast<uint16_t>(10000ULL * dropped / total) : 0;
    state_ = v.state;
    follow_mission(view_.status(), v.position_ned_m, now);
    const uint8_t vtol = vtol_.update(v.body_to_ned);
    if (schedule_.due(mav::Stream::kHeartbeat, now)) {
      broadcast(mav::heartbeat(v), now);
      broadcast(mission_current(), now);
    }
    if (schedule_.due(mav::Stream::kSysStatus, now)) {
      broadcast(mav::sys_status(v), now);
      broadcast(mav::extended_sys_state(v, vtol), now);
      broadcast(mav::battery_status(v), now);
    }
    if (schedule_.due(mav::Stream::kAttitude, now)) {
      broadcast(mav::attitude(v), now);
      broadcast(mav::attitude_quaternion(v), now);
    }
    if (schedule_.due(mav::Stream::kPosition, now)) {
      broadcast(mav::local_position_ned(v), now);
      broadcast(mav::global_position_int(v), now);
    }
    if (schedule_.due(mav::Stream::kGps, now)) broadcast(mav::gps_raw_int(v), now);
    if (schedule_.due(mav::Stream::kHud, now)) broadcast(mav::vfr_hud(v), now);
  }

  // Text in MAVLink 2 chunks of 50 characters sharing one id.
  void send_statustext(uint8_t severity, const char* text, uint64_t now) {
    mav::Statustext m;
    m.severity = severity;
    const std::size_t len = std::strlen(text);
    m.id = len > sizeof(m.text) ? ++statustext_id_ : 0;
    for (std::size_t at = 0, chunk = 0; at < len || chunk == 0; at += sizeof(m.text), ++chunk) {
      std::memset(m.text, 0, sizeof(m.text));
      std::memcpy(m.text, text + at, std::min(sizeof(m.text), len - at));
      m.chunk_seq = static_cast<uint8_t>(chunk);
      broadcast(m, now);
    }
  }

  void forward_log_messages() {
    msg::LogMessage lm{};
    const uint64_t now = wall_us();
    for (int i = 0; i < 8 && log_sub_.update(&lm); ++i) {
      lm.text[sizeof(lm.text) - 1] = '\0';
      send_statustext(lm.severity, lm.text, now);
    }
  }

  // ---- receiving
  void receive(uint64_t now) {
    uint8_t buf[2048];
    for (int i = 0; i < kMaxDatagramsPerCycle; ++i) {
      mav::UdpEndpoint from;
      const int n = socket_.receive(buf, sizeof(buf), &from);
      if (n < 0) break;
      const int peer = peers_.heard(from, now);
      for (int k = 0; k < n; ++k) {
        if (parser_.push(buf[k])) handle(parser_.frame(), peer, now);
      }
      parser_.end_of_datagram();
    }
    // A byte stream, no datagrams: a frame may span reads, and the parser resynchronizes on
    // the next start byte after noise.
    uint8_t bytes[kSerialReadBytes];
    const int n = serial_.read(bytes, sizeof(bytes));
    for (int k = 0; k < n; ++k) {
      if (serial_parser_.push(bytes[k])) handle(serial_parser_.frame(), kSerialPeer, now);
    }
    // Whole frames the HITL link's driver checked once; parsed again as any link's bytes.
    msg::MavlinkFrame in{};
    for (int i = 0; i < kMaxHitlFramesPerCycle && hitl_in_sub_.update(&in); ++i) {
      for (uint16_t k = 0; k < in.size && k < sizeof(in.bytes); ++k) {
        if (hitl_parser_.push(in.bytes[k])) handle(hitl_parser_.frame(), kHitlPeer, now);
      }
      hitl_parser_.end_of_datagram();
    }
  }

  bool for_us(uint8_t system, uint8_t component) {
    const bool ok =
        system == sender_.system_id && (component == 0 || component == sender_.component_id);
    if (!ok) ++wrong_target_;
    return ok;
  }

  void handle(const mav::Frame& f, int peer, uint64_t now) {
    mav::Heartbeat hb;
    mav::CommandLong cl;
    mav::CommandInt ci;
    mav::ParamRequestList pl;
    mav::ParamRequestRead pr;
    mav::ParamSet ps;
    if (f.decode_as(&hb)) {
      if (hb.type == mav::kMavTypeGcs) link_heartbeat(now);
    } else if (f.decode_as(&cl)) {
      if (for_us(cl.target_system, cl.target_component))
        command(cl.command, mav::translate(cl, home_), f, peer, now);
    } else if (f.decode_as(&ci)) {
      if (for_us(ci.target_system, ci.target_component))
        command(ci.command, mav::translate(ci, home_), f, peer, now);
    } else if (f.decode_as(&pl)) {
      if (for_us(pl.target_system, pl.target_component)) {
        list_peer_ = peer;
        list_next_ = 0;
        list_active_ = true;
      }
    } else if (f.decode_as(&pr)) {
      if (for_us(pr.target_system, pr.target_component)) param_read(pr, peer, now);
    } else if (f.decode_as(&ps)) {
      if (for_us(ps.target_system, ps.target_component)) param_set(ps, peer, now);
    } else {
      handle_mission(f, {f.system_id, f.component_id, peer}, now);
    }
  }

  void handle_mission(const mav::Frame& f, const mav::MissionPartner& from, uint64_t now) {
    mav::MissionCount count;
    mav::MissionItemInt item;
    mav::MissionRequestInt request;
    mav::MissionRequestList list;
    mav::MissionAck ack;
    mav::MissionClearAll clear;
    if (f.decode_as(&item)) {
      if (for_us(item.target_system, item.target_component)) mission_.on_item(item, from, now);
    } else if (f.decode_as(&request)) {
      if (for_us(request.target_system, request.target_component))
        mission_.on_request(request, from, now);
    } else if (f.decode_as(&count)) {
      if (for_us(count.target_system, count.target_component)) mission_.on_count(count, from, now);
    } else if (f.decode_as(&list)) {
      if (for_us(list.target_system, list.target_component))
        mission_.on_request_list(list, from, now);
    } else if (f.decode_as(&ack)) {
      if (for_us(ack.target_system, ack.target_component)) mission_.on_ack(ack, from);
    } else if (f.decode_as(&clear)) {
      if (for_us(clear.target_system, clear.target_component)) mission_.on_clear_all(clear, from);
    }
  }

  // ---- mission protocol output (MissionOutbox)
  template <class Message>
  static Message addressed_to(const mav::MissionPartner& to) {
    Message m;
    m.target_system = to.system_id;
    m.target_component = to.component_id;
    return m;
  }
  void send_request(const mav::MissionPartner& to, uint16_t seq) override {
    auto m = addressed_to<mav::MissionRequestInt>(to);
    m.seq = seq;
    send_to(m, to.peer);
  }
  void send_ack(const mav::MissionPartner& to, uint8_t result, uint8_t mission_type) override {
    auto m = addressed_to<mav::MissionAck>(to);
    m.type = result;
    m.mission_type = mission_type;
    send_to(m, to.peer);
  }
  void send_count(const mav::MissionPartner& to, uint16_t count) override {
    auto m = addressed_to<mav::MissionCount>(to);
    m.count = count;
    send_to(m, to.peer);
  }
  void send_item(const mav::MissionPartner& to, const mav::MissionItemInt& item) override {
    send_to(item, to.peer);
  }
  bool submit_plan(const char* scenario_yaml, bool land_at_end) override {
    if (!trajectory_msg::set_mission_text(scenario_yaml, &request_)) return false;
    plan_lands_ = land_at_end;
    plan_sequence_ = next_command_sequence();
    publish_mission_request(msg::MissionRequest::KIND_MISSION, plan_sequence_);
    return true;
  }
  void statustext(const char* text) override { send_statustext(kSeverityWarning, text, wall_us()); }

  void publish_mission_request(uint8_t kind, uint32_t sequence) {
    request_.timestamp = time::now_us();
    request_.kind = kind;
    request_.sequence = sequence;
    request_.source = VehicleCommand::SOURCE_OFFBOARD;
    if (kind != msg::MissionRequest::KIND_MISSION) request_.text_length = 0;
    mission_request_pub_.publish(request_);
  }

  uint32_t next_command_sequence() { return kSequenceBase | (next_sequence_++ & ~kSequenceBase); }

  bool take_token() {
    const uint64_t now = wall_us();
    const double dt_s = static_cast<double>(now - last_refill_us_) * 1e-6;
    last_refill_us_ = now;
    tokens_ = std::min(command_rate_hz_, tokens_ + dt_s * command_rate_hz_);
    if (tokens_ < 1.0) {
      ++rate_limited_;
      return false;
    }
    tokens_ -= 1.0;
    return true;
  }

  void publish_command(uint16_t command, double p0, uint32_t sequence) {
    VehicleCommand c{};
    c.timestamp = time::now_us();
    c.command = command;
    c.param[0] = p0;
    c.sequence = sequence;
    // A ground station on this link is an offboard link: its traffic keeps the link alive.
    c.source = VehicleCommand::SOURCE_OFFBOARD;
    command_pub_.publish(c);
  }

  void link_heartbeat(uint64_t now) {
    if (now - last_link_heartbeat_us_ < kLinkHeartbeatPeriodUs || !take_token()) return;
    last_link_heartbeat_us_ = now;
    publish_command(VehicleCommand::CMD_LINK_HEARTBEAT, 0.0, 0);
  }

  void ack(uint16_t command, uint8_t result, int32_t reason, uint8_t system, uint8_t component,
           int peer) {
    mav::CommandAck a;
    a.command = command;
    a.result = result;
    a.result_param2 = reason;
    a.target_system = system;
    a.target_component = component;
    send_to(a, peer);
  }

  void command(uint16_t mav_command, const mav::Translation& t, const mav::Frame& f, int peer,
               uint64_t now) {
    if (!t.ok) {
      ack(mav_command, t.result, 0, f.system_id, f.component_id, peer);
      char text[112];
      std::snprintf(text, sizeof(text), "command %u refused: %s", mav_command, t.reason);
      send_statustext(kSeverityWarning, text, now);
      return;
    }
    const uint32_t sequence = next_command_sequence();
    const bool planned = t.action == mav::Action::kReturn || t.action == mav::Action::kGoto;
    const mav::PendingCommand p{sequence,
                                mav_command,
                                static_cast<uint8_t>(peer),
                                f.system_id,
                                f.component_id,
                                now,
                                now + (planned ? kInProgressAfterUs : kAckTimeoutUs),
                                false,
                                planned,
                                false};
    if (!take_token() || !pending_.add(p)) {
      ack(mav_command, mav::kResultTemporarilyRejected, 0, f.system_id, f.component_id, peer);
      return;
    }
    if (planned) {
      for (int i = 0; i < 3; ++i) request_.target_ned_m[i] = t.goto_ned_m[i];
      publish_mission_request(t.action == mav::Action::kGoto ? msg::MissionRequest::KIND_GOTO
                                                             : msg::MissionRequest::KIND_RETURN,
                              sequence);
      return;
    }
    const double p0 = t.action == mav::Action::kDisarm    ? (t.force ? 1.0 : 0.0)
                      : t.action == mav::Action::kTakeoff ? t.takeoff_height_m
                                                          : 0.0;
    publish_command(vehicle_command_of(t.action), p0, sequence);
  }

  void relay_acks(uint64_t now) {
    msg::VehicleCommandAck a{};
    for (int i = 0; i < 8 && ack_sub_.update(&a); ++i) {
      a.reason_text[sizeof(a.reason_text) - 1] = '\0';
      const bool accepted = a.result == msg::VehicleCommandAck::RESULT_ACCEPTED;
      if (!accepted) {
        char text[112];
        std::snprintf(text, sizeof(text), "command refused: %s", a.reason_text);
        send_statustext(kSeverityWarning, text, now);
      }
      mav::PendingCommand p;
      if (!pending_.take(a.sequence, &p)) continue;
      ack(p.mav_command, accepted ? mav::kResultAccepted : mav::kResultDenied, a.reason,
          p.system_id, p.component_id, p.peer);
    }
    mav::PendingCommand p;
    while (pending_.mark_in_progress(now, kPlanTimeoutUs, &p))  // a plan takes longer: say so
      ack(p.mav_command, mav::kResultInProgress, 0, p.system_id, p.component_id, p.peer);
    while (pending_.take_expired(now, &p)) {
      ack(p.mav_command, mav::kResultFailed, 0, p.system_id, p.component_id, p.peer);
    }
  }

  // An upload in hold starts at the hold point; a mission that ends in NAV_LAND lands when its
  // trajectory is complete (not when a failsafe or a replan ended it).
  void follow_mission(const msg::CommanderStatus& cs, const Eigen::Vector3d& position_ned_m,
                      uint64_t now) {
    using CS = msg::CommanderStatus;
    const bool flying = mission_trajectory_id_ != 0 && cs.nav_state == CS::NAV_MISSION &&
                        cs.trajectory_id == mission_trajectory_id_;
    if (flying && !mission_flying_)  // (re)started: from its first item
      progress_.start(mission_.stored_items(), mission_.stored_count(), home_);
    mission_flying_ = flying;
    uint16_t seq = 0;
    if (flying && progress_.update(position_ned_m, &seq)) {
      mav::MissionItemReached r;
      r.seq = seq;
      broadcast(r, now);
    }
    if (cs.nav_state == CS::NAV_HOLD) {
      mission_.set_start(msg::to_eigen(cs.hold_position_m));
    } else {
      mission_.set_start(std::nullopt);
    }
    if (land_trajectory_id_ == 0 || cs.nav_state != CS::NAV_HOLD || !cs.mission_complete ||
        cs.trajectory_id != land_trajectory_id_)
      return;
    land_trajectory_id_ = 0;
    publish_command(VehicleCommand::CMD_LAND, 0.0, 0);
  }

  // MAV_MISSION_STATE: 1 no mission, 2 not started, 3 active, 4 paused, 5 complete.
  mav::MissionCurrent mission_current() const {
    mav::MissionCurrent m;
    m.total = static_cast<uint16_t>(mission_.stored_count());
    m.seq = progress_.active() ? progress_.current_seq() : 0;
    m.mission_state = m.total == 0           ? 1
                      : !progress_.active()  ? 2
                      : progress_.complete() ? 5
                      : mission_flying_      ? 3
                                             : 4;
    return m;
  }

  // The planner's verdicts: on this link's mission upload, or on a return / reposition.
  void relay_mission_acks(uint64_t now) {
    msg::MissionAck a{};
    for (int i = 0; i < 8 && mission_ack_sub_.update(&a); ++i) {
      a.reason_text[sizeof(a.reason_text) - 1] = '\0';
      const bool accepted = a.result == msg::MissionAck::RESULT_ACCEPTED;
      if (a.sequence == plan_sequence_ && mission_.planning()) {
        if (accepted) {
          land_trajectory_id_ = plan_lands_ ? a.trajectory_id : 0;
          mission_trajectory_id_ = a.trajectory_id;
          progress_.stop();
        }
        mission_.on_plan_verdict(accepted, a.reason_text);
        continue;
      }
      mav::PendingCommand p;
      if (!pending_.take(a.sequence, &p)) continue;  // another link's request
      if (!accepted) {
        char text[160];
        std::snprintf(text, sizeof(text), "command %u refused: %s", p.mav_command, a.reason_text);
        send_statustext(kSeverityWarning, text, now);
      }
      ack(p.mav_command, accepted ? mav::kResultAccepted : mav::kResultDenied, 0, p.system_id,
          p.component_id, p.peer);
      // In hold the plan waits for a start (in a mission it takes over by itself); return and
      // reposition mean "fly there now".
      if (accepted && state_ == commander::State::kHold)
        publish_command(VehicleCommand::CMD_MISSION_START, 0.0, 0);
    }
  }

  // ---- parameters
  void continue_param_list() {
    for (int i = 0; list_active_ && i < kParamsPerCycle; ++i) {
      send_to(mav::param_value(static_cast<param::Id>(list_next_)), list_peer_);
      list_active_ = ++list_next_ < param::kParamCount;
    }
  }

  void param_read(const mav::ParamRequestRead& r, int peer, uint64_t now) {
    param::Id id{};
    const bool found =
        r.param_index >= 0 ? r.param_index < param::kParamCount : mav::find_param(r.param_id, &id);
    if (r.param_index >= 0) id = static_cast<param::Id>(r.param_index);
    if (!found) {
      send_statustext(kSeverityWarning, "parameter read: no such parameter", now);
      return;
    }
    send_to(mav::param_value(id), peer);
  }

  void param_set(const mav::ParamSet& s, int peer, uint64_t now) {
    param::Id id{};
    if (!mav::find_param(s.param_id, &id)) {
      send_statustext(kSeverityWarning, "parameter set: no such parameter", now);
      return;
    }
    double value = 0.0;
    std::string err;
    const param::Def& d = *param::definition(id);
    if (mav::value_of_set(s, d, &value, &err) &&
        param::set_at_runtime(id, value, view_.airborne(), &err) == param::SetResult::kOk) {
      msg::ParameterUpdate u{};
      u.timestamp = time::now_us();
      u.instance = param::change_count();
      param_update_pub_.publish(u);
      broadcast(mav::param_value(id), now);  // every ground station sees the new value
      return;
    }
    send_to(mav::param_value(id), peer);  // the value it still has
    send_statustext(kSeverityWarning, err.c_str(), now);
  }

  mav::UdpSocket socket_;
  mav::SerialPort serial_;
  mav::PeerTable peers_{{}};
  mav::Parser parser_;
  mav::Parser serial_parser_;
  mav::Parser hitl_parser_;
  bool hitl_ = false;
  mav::Sender sender_;
  mav::StreamSchedule schedule_;
  mav::PendingCommands pending_;
  mav::VtolStateTracker vtol_;
  mav::MissionProtocol mission_{this};
  msg::MissionRequest request_{};
  uint32_t plan_sequence_ = 0;
  bool plan_lands_ = false;             // the mission being planned ends in NAV_LAND
  uint32_t land_trajectory_id_ = 0;     // the accepted one that does: land when it is complete
  uint32_t mission_trajectory_id_ = 0;  // of the accepted upload
  bool mission_flying_ = false;         // the commander flies it
  mav::MissionProgress progress_;
  commander::State state_ = commander::State::kDisarmed;  // as the last telemetry saw it
  mav::Home home_;
  VehicleViewReader view_;
  uint32_t param_changes_seen_ = 0;
  double command_rate_hz_ = 20.0;
  double tokens_ = 0.0;
  uint64_t last_refill_us_ = 0;
  uint64_t last_link_heartbeat_us_ = 0;
  uint32_t next_sequence_ = 0;
  uint16_t statustext_id_ = 0;
  bool list_active_ = false;
  int list_next_ = 0;
  int list_peer_ = 0;
  uint32_t wrong_target_ = 0;
  uint32_t rate_limited_ = 0;
  uint32_t frames_out_ = 0;
  uint32_t send_failures_ = 0;
  std::atomic<bool> running_{false};
  std::thread thread_;
  bus::Subscription<msg::VehicleCommandAck> ack_sub_{0};
  bus::Subscription<msg::LogMessage> log_sub_{0};
  bus::Publication<VehicleCommand> command_pub_{-1};
  bus::Publication<msg::ParameterUpdate> param_update_pub_{-1};
  bus::Subscription<msg::MissionAck> mission_ack_sub_{0};
  bus::Publication<msg::MissionRequest> mission_request_pub_{-1};
  bus::Subscription<msg::MavlinkFrame> hitl_in_sub_{msg::MavlinkFrame::INSTANCE_FROM_LINK};
  bus::Publication<msg::MavlinkFrame> hitl_pub_{msg::MavlinkFrame::INSTANCE_TO_LINK};
};

}  // namespace apflight::mavlink_module

APFLIGHT_MODULE(mavlink, apflight::mavlink_module::MavlinkModule)
