// mavlink module: the MAVLink 2 link to ground stations (QGroundControl, MAVSDK, pymavlink)
// over UDP and, for a telemetry radio, a serial device (both at once when both are set up).
// Telemetry streams at their MAV_RATE_* rates, commands onto vehicle_command (their COMMAND_ACK
// from the commander's vehicle_command_ack), the PARAM protocol over the whole parameter table,
// STATUSTEXT for every log message and refused command. A ground station's HEARTBEAT is an offboard
// link heartbeat, the same one the DDS link gives the commander.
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
#include "bus/topic.hpp"
#include "mavlink/commands.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/link_budget.hpp"
#include "mavlink/mav_enums.hpp"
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

namespace apflight::mavlink_module {

namespace mav = mavlink;
using msg::VehicleCommand;

namespace {

constexpr int kMaxDatagramsPerCycle = 64;
constexpr uint64_t kMaxWaitUs = 1000;
constexpr uint64_t kAckTimeoutUs = 1'000'000;         // no answer from the commander: failed
constexpr uint64_t kLinkHeartbeatPeriodUs = 200'000;  // GCS heartbeats forwarded at most 5 Hz
constexpr int kParamsPerCycle = 8;                    // PARAM_VALUEs of a list per cycle
constexpr uint32_t kSequenceBase = 0x80000000u;       // vehicle_command sequences of this link
constexpr uint8_t kSeverityWarning = 4;
// The peer index of the serial link (UDP peers are 0 .. PeerTable::kMaxPeers - 1).
constexpr int kSerialPeer = mav::PeerTable::kMaxPeers;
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
  }
  return VehicleCommand::CMD_HOLD;
}

}  // namespace

class MavlinkModule final : public module::Module {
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
    if (!socket_.is_open() && !serial_.is_open()) return true;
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
                 "mavlink: UDP %s, serial %s, %u frames in, %u dropped (%u checksum, %u unknown, "
                 "%u truncated), %u wrong target, %u rate-limited, %u out, %u send failures\n",
                 socket_.is_open() ? "on" : "off", serial_.is_open() ? "on" : "off", s.frames,
                 s.dropped(), s.bad_checksum, s.unknown_message, s.truncated, wrong_target_,
                 rate_limited_, frames_out_, send_failures_);
  }

 private:
  void thread_main() {
    while (running_.load(std::memory_order_relaxed)) {
      const uint64_t now = wall_us();
      if (param::change_count() != param_changes_seen_) read_params(now);
      receive(now);
      relay_acks(now);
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
    const std::array<double, mav::StreamSchedule::kCount> rates = stream_rates_hz();
    for (int i = 0; i < mav::StreamSchedule::kCount; ++i)
      schedule_.set_rate(static_cast<mav::Stream>(i), rates[static_cast<std::size_t>(i)], now);
  }

  static std::array<double, mav::StreamSchedule::kCount> stream_rates_hz() {
    std::array<double, mav::StreamSchedule::kCount> r{};
    auto at = [&r](mav::Stream s) -> double& { return r[static_cast<std::size_t>(s)]; };
    at(mav::Stream::kHeartbeat) = 1.0;
    at(mav::Stream::kSysStatus) = param::get(param::Id::MAV_RATE_SYS);
    at(mav::Stream::kAttitude) = param::get(param::Id::MAV_RATE_ATT);
    at(mav::Stream::kPosition) = param::get(param::Id::MAV_RATE_POS);
    at(mav::Stream::kGps) = param::get(param::Id::MAV_RATE_GPS);
    at(mav::Stream::kHud) = param::get(param::Id::MAV_RATE_HUD);
    return r;
  }

  // A radio at a baud rate below what the streams need drops frames at random: say so at once.
  void check_serial_budget(const char* device) {
    const int baud = param::get_int(param::Id::MAV_SER_BAUD);
    const mav::LinkBudget b = mav::link_budget(stream_rates_hz(), baud);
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

  // To one peer: a UDP ground station (its PeerTable index) or the serial link (kSerialPeer).
  template <class Message>
  void send_to(const Message& m, int peer) {
    uint8_t frame[mav::kMaxFrameBytes];
    const std::size_t n = mav::encode_message(m, sender_, nullptr, frame);
    count_sent(peer == kSerialPeer ? serial_.write(frame, n)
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
  }

  // Both links' parser counts.
  mav::ParserStats parser_stats() const {
    mav::ParserStats t = parser_.stats();
    const mav::ParserStats& s = serial_parser_.stats();
    t.frames += s.frames;
    t.bad_checksum += s.bad_checksum;
    t.unknown_message += s.unknown_message;
    t.truncated += s.truncated;
    t.bad_signature += s.bad_signature;
    t.unsigned_frame += s.unsigned_frame;
    t.skipped_bytes += s.skipped_bytes;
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
    const uint8_t vtol = vtol_.update(v.body_to_ned);
    if (schedule_.due(mav::Stream::kHeartbeat, now)) broadcast(mav::heartbeat(v), now);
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
    }
  }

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
    const uint32_t sequence = kSequenceBase | (next_sequence_++ & ~kSequenceBase);
    const mav::PendingCommand p{
        sequence,       mav_command, static_cast<uint8_t>(peer), f.system_id,
        f.component_id, now,         now + kAckTimeoutUs,        false};
    if (!take_token() || !pending_.add(p)) {
      ack(mav_command, mav::kResultTemporarilyRejected, 0, f.system_id, f.component_id, peer);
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
    while (pending_.take_expired(now, &p)) {
      ack(p.mav_command, mav::kResultFailed, 0, p.system_id, p.component_id, p.peer);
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
  mav::Sender sender_;
  mav::StreamSchedule schedule_;
  mav::PendingCommands pending_;
  mav::VtolStateTracker vtol_;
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
};

}  // namespace apflight::mavlink_module

APFLIGHT_MODULE(mavlink, apflight::mavlink_module::MavlinkModule)
