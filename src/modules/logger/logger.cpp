// SPDX-License-Identifier: BSD-3-Clause
#include "logger/logger.hpp"

#include <sys/stat.h>

#include <cstring>

#include "bus/topic.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"

#ifndef APFLIGHT_VERSION
#define APFLIGHT_VERSION "unknown"
#endif

namespace apflight::logger {

namespace {
using msg::TopicId;
// What a flight log holds. Rates are chosen for analysis of the 50 Hz MPC and 400 Hz loops.
constexpr ProfileEntry kProfile[] = {
    {TopicId::vehicle_state, 0, false},
    {TopicId::sim_ground_truth, 0, false},
    {TopicId::mpc_command, 0, false},
    {TopicId::mpc_status, 0, false},
    {TopicId::mpc_timing, 0, true},
    {TopicId::trajectory_reference, 0, false},
    {TopicId::rate_setpoint, 0, false},
    {TopicId::motor_thrust, 0, false},
    {TopicId::aero_estimate, 10000, false},
    {TopicId::estimator_status, 10000, false},
    {TopicId::commander_status, 0, false},
    {TopicId::vehicle_command, 0, false},
    {TopicId::vehicle_command_ack, 0, false},
    {TopicId::sensor_imu, 0, false},
    {TopicId::sensor_gnss, 0, false},
    {TopicId::sensor_baro, 0, false},
    {TopicId::sensor_mag, 0, false},
    {TopicId::dshot_frames, 10000, false},
    {TopicId::trajectory, 0, false},
    // Every plan asked for and its answer. The answer's plan_ms is wall-clock, but a log
    // without the plans would not show them: a flight with replans is not bit-reproducible.
    {TopicId::mission_request, 0, false},
    {TopicId::mission_ack, 0, false},
    {TopicId::work_queue_status, 0, true},
    {TopicId::hitl_status, 0, true},
    {TopicId::wind_estimate, 50000, false},
    {TopicId::sensor_airspeed, 0, false},
    // PX4's topics (px4_topics module), at the rates of PX4's default logger profile, for
    // Flight Review, pyulog and PlotJuggler.
    {TopicId::vehicle_local_position, 10000, false},
    {TopicId::vehicle_attitude, 10000, false},
    {TopicId::vehicle_angular_velocity, 10000, false},
    {TopicId::vehicle_rates_setpoint, 10000, false},
    {TopicId::vehicle_attitude_setpoint, 0, false},
    {TopicId::vehicle_local_position_setpoint, 100000, false},
    {TopicId::vehicle_gps_position, 0, false},
    {TopicId::vehicle_status, 0, false},
    {TopicId::actuator_motors, 10000, false},
    {TopicId::battery_status, 200000, false},
};
}  // namespace

bool Logger::start(const module::StartContext& ctx) {
  if (!param::get_bool(param::Id::LOG_ENABLE)) return true;
  lockstep_ = ctx.lockstep;
  ::mkdir(ctx.output_dir, 0755);
  for (int i = 0; i < 1000; ++i) {
    std::snprintf(path_, sizeof(path_), "%s/flight_%03d.ulg", ctx.output_dir, i);
    struct stat st {};
    if (::stat(path_, &st) != 0) break;
  }
  file_ = std::fopen(path_, "wb");
  if (file_ == nullptr) {
    std::fprintf(stderr, "logger: cannot open %s: %s\n", path_, std::strerror(errno));
    return false;
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  if (lockstep_) {
    file_sink_ = std::make_unique<FileSink>(file_);
    writer_ = std::make_unique<ulog::Writer>(file_sink_.get());
  } else {
    ring_ = std::make_unique<RingSink>(
        file_, static_cast<std::size_t>(param::get_int(param::Id::LOG_BUFFER_KB)) * 1024u);
    writer_ = std::make_unique<ulog::Writer>(ring_.get());
  }
  logged_count_ = 0;
  for (const ProfileEntry& e : kProfile) {
    if (e.wall_clock && lockstep_) continue;
    logged_[logged_count_] = {e, static_cast<uint16_t>(logged_count_), 0, 0};
    ++logged_count_;
  }
  write_definitions();
  running_ = true;
  ScheduleOnInterval(kPollIntervalUs);
  return true;
}

void Logger::write_definitions() {
  ulog::Writer& w = *writer_;
  w.header(time::now_us());
  w.flag_bits();
  for (int i = 0; i < logged_count_; ++i) {
    const msg::TopicMeta& m = msg::kTopicMeta[static_cast<int>(logged_[i].entry.topic)];
    w.format(m.name, m.ulog_format);
  }
  w.info_string("sys_name", "apflight");
  w.info_string("ver_sw", APFLIGHT_VERSION);
  w.info_string("sys_toolchain", "gcc");
  for (int i = 0; i < param::kParamCount; ++i) {
    const param::Def& d = param::kDefs[i];
    const double v = param::get(static_cast<param::Id>(i));
    if (d.type == param::Type::kFloat) {
      w.parameter_float(d.name, static_cast<float>(v));
    } else {
      w.parameter_int32(d.name, static_cast<int32_t>(v));
    }
  }
  for (int i = 0; i < logged_count_; ++i) {
    w.add_logged(logged_[i].msg_id, 0,
                 msg::kTopicMeta[static_cast<int>(logged_[i].entry.topic)].name);
  }
}

void Logger::poll_topic(int index) {
  Logged& l = logged_[index];
  const msg::TopicMeta& meta = msg::kTopicMeta[static_cast<int>(l.entry.topic)];
  const bus::TopicBufferBase& buf = msg::topic_buffer(l.entry.topic);
  const uint64_t newest = buf.generation(0);
  if (newest == l.last_gen) return;
  const uint64_t now = time::now_us();
  if (l.entry.interval_us > 0 && l.last_log_us != 0 && now - l.last_log_us < l.entry.interval_us)
    return;
  if (meta.size_bytes > scratch_.size()) return;
  // Queued topics: every message still in the ring, in order. Others: the newest.
  uint64_t first = newest;
  if (meta.queue_length > 1 && l.entry.interval_us == 0) {
    const uint64_t q = static_cast<uint64_t>(meta.queue_length);
    first = l.last_gen + 1;
    if (newest - l.last_gen > q) first = newest - q + 1;
  }
  for (uint64_t g = first; g <= newest; ++g) {
    if (!buf.copy_generation(0, g, scratch_.data())) continue;
    writer_->data(l.msg_id, scratch_.data(), meta.size_no_padding);
  }
  l.last_gen = newest;
  l.last_log_us = now;
}

void Logger::Run() {
  if (!running_) return;
  for (int i = 0; i < logged_count_; ++i) poll_topic(i);
  // Text events also go out as ULog logging messages.
  msg::LogMessage lm{};
  while (log_sub_.update(&lm)) {
    lm.text[sizeof(lm.text) - 1] = '\0';
    writer_->logging(static_cast<ulog::LogLevel>('0' + (lm.severity > 7 ? 7 : lm.severity)),
                     lm.timestamp, lm.text);
  }
  const uint64_t dropped = writer_->messages_dropped();
  if (dropped != dropped_reported_ && !lockstep_) {
    // Duration unknown at this level: report one poll interval per burst of drops.
    if (writer_->dropout(static_cast<uint16_t>(kPollIntervalUs / 1000 + 1)))
      dropped_reported_ = dropped;
  }
}

void Logger::stop() {
  if (!running_) return;
  ScheduleClear();
  Run();  // last samples
  running_ = false;
  if (ring_) ring_->flush_and_stop();
  std::fflush(file_);
  std::fclose(file_);
  file_ = nullptr;
}

void Logger::print_status(std::FILE* out) const {
  std::fprintf(out, "logger: %s, %d topics, %llu bytes, %llu messages dropped\n", path_,
               logged_count_,
               static_cast<unsigned long long>(writer_ ? writer_->bytes_written() : 0),
               static_cast<unsigned long long>(dropped_messages()));
}

}  // namespace apflight::logger

APFLIGHT_MODULE(logger, apflight::logger::Logger)
