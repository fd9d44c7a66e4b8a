// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_gcs/telemetry_view.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace apflight::gcs {

namespace {

const char* nav_name(uint8_t s) {
  switch (s) {
    case msg::CommanderStatus::NAV_DISARMED: return "DISARMED";
    case msg::CommanderStatus::NAV_ARMED: return "ARMED";
    case msg::CommanderStatus::NAV_TAKEOFF: return "TAKEOFF";
    case msg::CommanderStatus::NAV_HOLD: return "HOLD";
    case msg::CommanderStatus::NAV_MISSION: return "MISSION";
    case msg::CommanderStatus::NAV_LAND: return "LAND";
  }
  return "?";
}

const char* mpc_name(uint8_t s) {
  switch (s) {
    case msg::MpcStatus::STATUS_OK: return "ok";
    case msg::MpcStatus::STATUS_QP_MAX_ITER: return "qp max iter";
    case msg::MpcStatus::STATUS_FAILED: return "FAILED";
    case msg::MpcStatus::STATUS_NO_TRAJECTORY: return "no trajectory";
    case msg::MpcStatus::STATUS_NO_STATE: return "no state";
  }
  return "?";
}

// Decodes one field of a ULog format ("double[3] position_m") at *offset into j.
void decode_field(const std::string& decl, const unsigned char* data, std::size_t* offset,
                  nlohmann::json* j) {
  const auto sp = decl.find(' ');
  std::string type = decl.substr(0, sp);
  const std::string name = decl.substr(sp + 1);
  int count = 0;
  if (const auto br = type.find('['); br != std::string::npos) {
    count = std::stoi(type.substr(br + 1));
    type = type.substr(0, br);
  }
  auto one = [&](nlohmann::json* v) {
    auto take = [&](auto x) {
      std::memcpy(&x, data + *offset, sizeof(x));
      *offset += sizeof(x);
      return x;
    };
    if (type == "double")
      *v = take(double{});
    else if (type == "float")
      *v = take(float{});
    else if (type == "uint64_t")
      *v = take(uint64_t{});
    else if (type == "int64_t")
      *v = take(int64_t{});
    else if (type == "uint32_t")
      *v = take(uint32_t{});
    else if (type == "int32_t")
      *v = take(int32_t{});
    else if (type == "uint16_t")
      *v = take(uint16_t{});
    else if (type == "int16_t")
      *v = take(int16_t{});
    else if (type == "uint8_t")
      *v = take(uint8_t{});
    else if (type == "int8_t")
      *v = take(int8_t{});
    else if (type == "bool")
      *v = take(uint8_t{}) != 0;
    else
      *v = take(char{});
  };
  if (type == "char" && count > 0) {
    const char* s = reinterpret_cast<const char*>(data + *offset);
    (*j)[name] = std::string(s, strnlen(s, static_cast<std::size_t>(count)));
    *offset += static_cast<std::size_t>(count);
  } else if (count > 0) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < count; ++i) {
      nlohmann::json v;
      one(&v);
      a.push_back(v);
    }
    (*j)[name] = a;
  } else {
    one(&(*j)[name]);
  }
}

}  // namespace

std::string to_json_line(const Received& r) {
  nlohmann::json j;
  j["topic"] = r.entry->name;
  j["receive_us"] = r.receive_mono_us;
  const msg::TopicMeta& meta = msg::kTopicMeta[static_cast<int>(r.entry->id)];
  std::stringstream fmt(meta.ulog_format);
  std::string decl;
  std::size_t offset = 0;
  const auto* bytes = static_cast<const unsigned char*>(r.data);
  while (std::getline(fmt, decl, ';')) {
    if (!decl.empty()) decode_field(decl, bytes, &offset, &j);
  }
  return j.dump();
}

void print_page(const GcsLink& link, std::FILE* out) {
  const msg::VehicleState& s = link.state;
  const msg::CommanderStatus& st = link.status;
  // Thrust-axis attitude: nose elevation above the horizon and heading of the body x axis.
  const double w = s.q[0], x = s.q[1], y = s.q[2], z = s.q[3];
  const double bx_n = 1 - 2 * (y * y + z * z), bx_e = 2 * (x * y + w * z),
               bx_d = 2 * (x * z - w * y);
  const double elevation_deg = std::asin(std::clamp(-bx_d, -1.0, 1.0)) * 180.0 / M_PI;
  const double heading_deg = std::atan2(bx_e, bx_n) * 180.0 / M_PI;
  const double speed =
      std::sqrt(s.velocity_mps[0] * s.velocity_mps[0] + s.velocity_mps[1] * s.velocity_mps[1] +
                s.velocity_mps[2] * s.velocity_mps[2]);
  std::fprintf(out, "vehicle %-12s  t %9.2f s   mode %-8s %s%s\n", link.vehicle().c_str(),
               static_cast<double>(s.timestamp) * 1e-6, nav_name(st.nav_state),
               st.armed ? "armed" : "disarmed", st.failsafe ? "  FAILSAFE" : "");
  std::fprintf(out, "position NED  %9.2f %9.2f %9.2f m    alt %7.2f m\n", s.position_m[0],
               s.position_m[1], s.position_m[2], -s.position_m[2]);
  std::fprintf(out, "velocity NED  %9.2f %9.2f %9.2f m/s  speed %6.2f m/s\n", s.velocity_mps[0],
               s.velocity_mps[1], s.velocity_mps[2], speed);
  std::fprintf(out, "thrust axis   elevation %6.1f deg  heading %7.1f deg\n", elevation_deg,
               heading_deg);
  std::fprintf(out, "mpc           %-13s solve %7.0f us  qp it %3u  fails %u\n",
               mpc_name(link.mpc.status), static_cast<double>(link.mpc_timing.total_us),
               link.mpc.qp_iterations, link.mpc.failure_count);
  std::fprintf(out, "c_z           %8.4f 1/m %s\n", link.aero.c_z,
               link.aero.valid ? "" : "(not valid)");
  const msg::WindEstimate& wd = link.wind;
  const double wind_speed = std::hypot(wd.wind_ned_mps[0], wd.wind_ned_mps[1]);
  // Meteorological convention: the direction the wind blows from.
  const double wind_from_deg =
      std::fmod(std::atan2(-wd.wind_ned_mps[1], -wd.wind_ned_mps[0]) * 180.0 / M_PI + 360.0, 360.0);
  std::fprintf(
      out, "wind          %5.1f m/s from %5.1f deg  sd %.2f m/s  airspeed %5.1f m/s %s%s\n",
      wind_speed, wind_from_deg,
      std::sqrt(std::max(
          0.0, static_cast<double>(wd.wind_variance_m2ps2[0] + wd.wind_variance_m2ps2[1]))),
      static_cast<double>(wd.airspeed_mps), wd.valid ? "" : "(not valid)",
      wd.pitot_failed ? "  PITOT FAILED" : (wd.pitot_in_use ? "  pitot" : ""));
  std::fprintf(out, "estimator     %s%s  pos sd %.2f m  gnss test %.2f  rejected %u\n",
               link.estimator.initialised ? "initialised" : "NOT initialised",
               link.estimator.dead_reckoning ? ", DEAD RECKONING" : "",
               static_cast<double>(s.position_std_m[0]),
               static_cast<double>(link.estimator.gnss_pos_test_ratio),
               link.estimator.gnss_rejected);
  std::fprintf(out, "link          out %u  in %u  rejected %u  dropped %u  %s\n",
               link.bridge.samples_out, link.bridge.samples_in, link.bridge.rejected_in,
               link.bridge.dropped_in, link.bridge.last_reason_text);
}

int watch(GcsLink& link, double duration_s, double refresh_hz, const bool& stop) {
  const bool tty = isatty(STDOUT_FILENO);
  const uint64_t start = monotonic_us();
  const uint64_t period = static_cast<uint64_t>(1e6 / refresh_hz);
  uint64_t next = start;
  while (!stop && (duration_s <= 0 || monotonic_us() - start < duration_s * 1e6)) {
    link.poll();
    if (monotonic_us() >= next) {
      next += period;
      if (tty) std::fputs("\x1b[H\x1b[2J", stdout);
      print_page(link, stdout);
      if (!tty) std::fputs("\n", stdout);
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return link.received[static_cast<int>(msg::TopicId::vehicle_state)] > 0 ? 0 : 1;
}

int record(GcsLink& link, const std::string& path, double duration_s, const bool& stop) {
  std::ofstream f(path);
  if (!f) {
    std::fprintf(stderr, "apflight-gcs: cannot write %s\n", path.c_str());
    return 2;
  }
  const uint64_t start = monotonic_us();
  uint64_t n = 0;
  while (!stop && (duration_s <= 0 || monotonic_us() - start < duration_s * 1e6)) {
    link.poll([&](const Received& r) {
      f << to_json_line(r) << "\n";
      ++n;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("apflight-gcs: recorded %llu samples to %s\n", static_cast<unsigned long long>(n),
              path.c_str());
  return n > 0 ? 0 : 1;
}

}  // namespace apflight::gcs
