// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/hitl_plant_link.hpp"

#include <cstdlib>

#include "dshot/dshot_frame.hpp"
#include "hitl/hil_actuators.hpp"
#include "param/param.hpp"

namespace apflight::sitl_app {

bool parse_sensor_gap(const std::string& text, SensorGap* gap, std::string* error) {
  const char* p = text.c_str();
  char* end = nullptr;
  gap->at_s = std::strtod(p, &end);
  const bool colon = end != p && *end == ':';
  const char* q = colon ? end + 1 : end;
  gap->duration_s = colon ? std::strtod(q, &end) : 0.0;
  if (!colon || end == q || *end != '\0' || !(gap->at_s > 0.0) || !(gap->duration_s > 0.0) ||
      !(gap->duration_s <= 10.0)) {
    *error = "bad --hitl-gap '" + text +
             "': expected T:S, S s without sensor samples T s after the vehicle holds its "
             "take-off height (T > 0, 0 < S <= 10)";
    return false;
  }
  return true;
}

bool PlantLink::open(const std::string& spec, int baud, uint64_t stale_after_us,
                     std::string* error) {
  baud_ = baud;
  stale_after_us_ = stale_after_us;
  // The board reads its GNSS fixes about the same home (MAV_HOME_*).
  home_ = {geo::LocalProjection(param::get(param::Id::MAV_HOME_LAT),
                                param::get(param::Id::MAV_HOME_LON)),
           param::get(param::Id::MAV_HOME_ALT)};
  link_.sender().system_id = 1;
  link_.sender().component_id = 200;  // the simulator
  return link_.open(spec, hitl::LinkRole::kSimulator, baud, error);
}

void PlantLink::send_samples(uint64_t now_us, bool in_gap) {
  msg::SensorImu imu{};
  msg::SensorMag mag{};
  msg::SensorBaro baro{};
  msg::SensorGnss gnss{};
  while (imu_sub_.update(&imu)) {
    pending_.has_imu = true;
    pending_.time_us = imu.timestamp_sample;
    pending_.gyro_radps = {imu.gyro_radps[0], imu.gyro_radps[1], imu.gyro_radps[2]};
    pending_.accel_mps2 = {imu.accel_mps2[0], imu.accel_mps2[1], imu.accel_mps2[2]};
  }
  while (mag_sub_.update(&mag)) {
    pending_.has_mag = true;
    pending_.field_gauss = {mag.field_gauss[0], mag.field_gauss[1], mag.field_gauss[2]};
  }
  while (baro_sub_.update(&baro)) {
    pending_.has_baro = true;
    pending_.pressure_pa = baro.pressure_pa;
    pending_.altitude_m = baro.altitude_m;
    pending_.temperature_c = baro.temperature_c;
  }
  const bool have_fix = gnss_sub_.update(&gnss);
  if (in_gap) {
    stats_.samples_withheld += pending_.has_imu ? 1 : 0;
    pending_ = hitl::SensorReading{};
    return;
  }
  if (pending_.has_imu || pending_.has_mag || pending_.has_baro) send_sample_frame(now_us);
  if (have_fix && gnss.fix_type != msg::SensorGnss::FIX_NONE) {
    hitl::GnssReading g;
    g.time_us = gnss.timestamp_sample;
    g.position_ned_m = {gnss.position_m[0], gnss.position_m[1], gnss.position_m[2]};
    g.velocity_ned_mps = {gnss.velocity_mps[0], gnss.velocity_mps[1], gnss.velocity_mps[2]};
    g.horizontal_std_m = g.vertical_std_m = gnss.position_std_m;
    g.fix_type = gnss.fix_type;
    g.satellites = gnss.satellites_used;
    if (link_.send(hitl::encode_gnss(g, home_))) ++stats_.fixes_sent;
  }
}

void PlantLink::send_sample_frame(uint64_t now_us) {
  if (!pending_.has_imu) pending_.time_us = now_us;
  if (link_.send(hitl::encode_sensor(pending_))) ++stats_.samples_sent;
  pending_ = hitl::SensorReading{};
}

void PlantLink::receive(uint64_t now_us) {
  link_.poll(4096, [&](const mavlink::Frame& f) {
    mavlink::HilActuatorControls m{};
    if (f.message_id == mavlink::Heartbeat::kId) ++stats_.board_heartbeats;
    if (!f.decode_as(&m)) {
      if (sink_ != nullptr) sink_->on_frame(f, now_us);
      return;
    }
    const hitl::DecodedActuators d = hitl::decode_actuators(m);
    if (!d.ok) {
      ++stats_.commands_rejected;  // the ESCs keep the last frames they had
      return;
    }
    ++stats_.commands;
    const uint64_t age_us = now_us > d.sample_time_us ? now_us - d.sample_time_us : 0;
    round_trip_.add(age_us);
    if (age_us > stale_after_us_) ++stats_.commands_stale;
    msg::DshotFrames out{};
    out.timestamp = now_us;
    for (int i = 0; i < hitl::kNumMotors; ++i)
      out.frame[i] = dshot::encode_frame(d.dshot_values[i], false);
    frames_pub_.publish(out);
  });
}

nlohmann::json PlantLink::to_json(double elapsed_s) const {
  const hitl::LinkStats& s = link_.stats();
  const mavlink::ParserStats& p = link_.parser_stats();
  const double capacity = baud_ > 0 ? baud_ / 10.0 : 0.0;
  const double out_bps = elapsed_s > 0 ? static_cast<double>(s.bytes_out) / elapsed_s : 0.0;
  const double in_bps = elapsed_s > 0 ? static_cast<double>(s.bytes_in) / elapsed_s : 0.0;
  nlohmann::json j = {{"udp", link_.is_udp()},
                      {"baud", link_.is_udp() ? 0 : baud_},
                      {"to_board",
                       {{"frames", s.frames_out},
                        {"bytes", s.bytes_out},
                        {"bytes_per_s", out_bps},
                        {"send_failures", s.send_failures},
                        {"hil_sensor", stats_.samples_sent},
                        {"hil_gps", stats_.fixes_sent},
                        {"samples_withheld_gap", stats_.samples_withheld}}},
                      {"from_board",
                       {{"frames", s.frames_in},
                        {"bytes", s.bytes_in},
                        {"bytes_per_s", in_bps},
                        {"bad_checksum", p.bad_checksum},
                        {"unknown_message", p.unknown_message},
                        {"skipped_bytes", p.skipped_bytes},
                        {"hil_actuator_controls", stats_.commands},
                        {"rejected", stats_.commands_rejected},
                        {"stale", stats_.commands_stale},
                        {"heartbeats", stats_.board_heartbeats}}},
                      {"round_trip_us",
                       {{"p50", round_trip_.quantile_us(0.5)},
                        {"p99", round_trip_.quantile_us(0.99)},
                        {"max", round_trip_.max_us()}}}};
  if (capacity > 0.0 && !link_.is_udp()) {
    j["load_to_board"] = out_bps / capacity;
    j["load_from_board"] = in_bps / capacity;
    j["load"] = std::max(out_bps, in_bps) / capacity;
  }
  return j;
}

}  // namespace apflight::sitl_app
