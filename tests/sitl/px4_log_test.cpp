// SPDX-License-Identifier: BSD-3-Clause
// The default flight's ULog (`make sitl`: 12 m/s circle, lyu_global) holds PX4's topics with
// PX4's field names, read back by an independent reader (@foxglove/ulog), and their values
// agree with the project's own topics of the same timestamp (read by the project's reader).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "geo/local_projection.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/sitl_flight.hpp"
#include "ulog/ulog_reader.hpp"

namespace {

using nlohmann::json;
using Record = std::map<std::string, std::vector<double>>;  // field -> elements
using ByTimestamp = std::map<uint64_t, Record>;

// Every record of the project's topics `topics`, by topic and timestamp, read with the
// project's own ULog reader.
std::map<std::string, ByTimestamp> project_records(const std::string& path,
                                                   const std::set<std::string>& topics) {
  std::ifstream f(path, std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(f),
                                std::istreambuf_iterator<char>()};
  apflight::ulog::Reader reader;
  std::string error;
  std::map<std::string, ByTimestamp> out;
  if (!reader.parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &error)) {
    ADD_FAILURE() << error;
    return out;
  }
  for (const auto& rec : reader.data()) {
    const auto& sub = reader.subscriptions().at(rec.msg_id);
    if (!topics.count(sub.message_name)) continue;
    Record r;
    for (const auto& field : sub.format->fields) {
      if (field.type == "char") continue;
      auto& v = r[field.name];
      for (int k = 0; k < std::max(1, field.array_size); ++k)
        v.push_back(reader.value(rec, field, k));
    }
    out[sub.message_name][static_cast<uint64_t>(r["timestamp"][0])] = r;
  }
  return out;
}

double num(const json& v) {
  return v.is_null() ? std::nan("") : v.get<double>();
}

// PX4's tail-sitter frame M (the hover's multicopter frame: x_M = z_B, y_M = y_B, z_M = -x_B)
// back to our body frame B: q_B = q_M * (+90 deg about y); rates (x, y, z)_B = (-z, y, x)_M.
Eigen::Quaterniond body_attitude(const json& q_m) {
  const Eigen::Quaterniond m(num(q_m[0]), num(q_m[1]), num(q_m[2]), num(q_m[3]));
  return m * Eigen::Quaterniond(std::sqrt(0.5), 0.0, std::sqrt(0.5), 0.0);
}
Eigen::Vector3d body_rates(double x_m, double y_m, double z_m) {
  return {-z_m, y_m, x_m};
}

// |angle| between two attitudes [rad] (sign-independent).
double angle_between(const Eigen::Quaterniond& a, const std::vector<double>& b) {
  return a.angularDistance(Eigen::Quaterniond(b[0], b[1], b[2], b[3]));
}

// One flight, its log read by both readers; every check below runs on it (one process: the
// flight is the expensive part).
class Px4Log {
 public:
  // Flies the default flight and reads its log; false (with a test failure) if that fails.
  static bool load() {
    flight_ = apflight::test_support::fly("px4_log_default",
                                          "--scenario circle --speed 12 --airframe lyu_global");
    EXPECT_EQ(flight_.exit_code, 0) << flight_.output;
    if (flight_.exit_code != 0) return false;
    const std::string ulog = flight_.out_dir + "/flight_000.ulg";
    const std::string dump = flight_.out_dir + "/px4_topics.json";
    const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
    EXPECT_NE(src, nullptr);
    if (src == nullptr) return false;
    std::string out;
    const int rc = apflight::test_support::run_command(
        std::string("node ") + src + "/tools/ulog_reader/dump_ulog.js --samples " +
            "vehicle_local_position,vehicle_attitude,vehicle_angular_velocity," +
            "vehicle_rates_setpoint,vehicle_attitude_setpoint,vehicle_gps_position," +
            "vehicle_status,actuator_motors,vehicle_local_position_setpoint,battery_status " +
            ulog + " > " + dump,
        &out);
    EXPECT_EQ(rc, 0) << out;
    if (rc != 0) return false;
    std::ifstream f(dump);
    foxglove_ = json::parse(f);
    for (const auto& [id, sub] : foxglove_["subscriptions"].items())
      by_name_[sub["name"].get<std::string>()] = &sub;
    project_ =
        project_records(ulog, {"vehicle_state", "rate_setpoint", "mpc_command", "sensor_gnss",
                               "motor_thrust", "commander_status", "trajectory_reference"});
    return true;
  }

  static void check_topics_and_field_names();
  static void check_estimate_topics();
  static void check_setpoints_and_motors();
  static void check_position_setpoint();
  static void check_gps();
  static void check_status();
  static void check_battery();

 private:
  // The foxglove subscription of a PX4 topic (fails the test if absent).
  static const json& px4(const std::string& name) {
    static const json empty = json{{"samples", json::array()}, {"fields", json::array()}};
    const auto it = by_name_.find(name);
    if (it == by_name_.end()) {
      ADD_FAILURE() << name << " not in the log";
      return empty;
    }
    return *it->second;
  }
  // The project's record of `topic` with this timestamp, or nullptr.
  static const Record* project(const std::string& topic, const json& sample) {
    const auto& t = project_[topic];
    const auto it = t.find(sample["timestamp"].get<uint64_t>());
    return it == t.end() ? nullptr : &it->second;
  }
  static double param(const std::string& name) {
    return foxglove_["parameters"][name].get<double>();
  }

  static inline apflight::test_support::FlightRun flight_;
  static inline json foxglove_;
  static inline std::map<std::string, const json*> by_name_;
  static inline std::map<std::string, ByTimestamp> project_;
};

void Px4Log::check_topics_and_field_names() {
  const std::map<std::string, std::vector<std::string>> expected = {
      {"vehicle_local_position",
       {"timestamp", "x",       "y",       "z",       "vx",       "vy",      "vz",
        "ax",        "ay",      "az",      "heading", "xy_valid", "z_valid", "v_xy_valid",
        "v_z_valid", "ref_lat", "ref_lon", "ref_alt", "eph",      "epv"}},
      {"vehicle_attitude", {"timestamp", "timestamp_sample", "q", "delta_q_reset"}},
      {"vehicle_angular_velocity", {"timestamp", "timestamp_sample", "xyz"}},
      {"vehicle_rates_setpoint", {"timestamp", "roll", "pitch", "yaw", "thrust_body"}},
      {"vehicle_attitude_setpoint", {"timestamp", "q_d", "thrust_body"}},
      {"vehicle_local_position_setpoint",
       {"timestamp", "x", "y", "z", "vx", "vy", "vz", "acceleration", "thrust", "yaw", "yawspeed"}},
      {"vehicle_gps_position",
       {"timestamp", "latitude_deg", "longitude_deg", "altitude_msl_m", "fix_type", "eph", "epv",
        "vel_n_m_s", "vel_e_m_s", "vel_d_m_s", "satellites_used"}},
      {"vehicle_status",
       {"timestamp", "arming_state", "nav_state", "vehicle_type", "is_vtol", "is_vtol_tailsitter",
        "in_transition_mode", "in_transition_to_fw"}},
      {"actuator_motors", {"timestamp", "control"}},
      {"battery_status",
       {"timestamp", "voltage_v", "current_a", "discharged_mah", "remaining", "connected"}},
  };
  for (const auto& [topic, fields] : expected) {
    const json& sub = px4(topic);
    std::set<std::string> have;
    for (const auto& f : sub["fields"]) have.insert(f.get<std::string>());
    for (const auto& f : fields) EXPECT_TRUE(have.count(f)) << topic << "." << f;
    EXPECT_GT(sub["samples"].size(), 0u) << topic;
  }
  // 100 Hz for the estimate over the whole flight (the logger's profile).
  const json& lp = px4("vehicle_local_position")["samples"];
  ASSERT_GT(lp.size(), 2u);
  const double span_s =
      (lp.back()["timestamp"].get<double>() - lp.front()["timestamp"].get<double>()) * 1e-6;
  EXPECT_GT(static_cast<double>(lp.size()), 0.95 * 100.0 * span_s);
}

void Px4Log::check_estimate_topics() {
  int matched = 0;
  for (const auto& s : px4("vehicle_local_position")["samples"]) {
    const Record* v = project("vehicle_state", s);
    if (v == nullptr) continue;
    ++matched;
    const char* pos[] = {"x", "y", "z"};
    const char* vel[] = {"vx", "vy", "vz"};
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(num(s[pos[i]]), v->at("position_m")[i],
                  1e-5 + 1e-6 * std::abs(v->at("position_m")[i]));
      EXPECT_NEAR(num(s[vel[i]]), v->at("velocity_mps")[i],
                  1e-5 + 1e-6 * std::abs(v->at("velocity_mps")[i]));
    }
    EXPECT_EQ(s["xy_valid"].get<bool>(), v->at("position_valid")[0] != 0.0);
  }
  EXPECT_EQ(matched, static_cast<int>(px4("vehicle_local_position")["samples"].size()));
  matched = 0;
  for (const auto& s : px4("vehicle_attitude")["samples"]) {
    const Record* v = project("vehicle_state", s);
    if (v == nullptr) continue;
    ++matched;
    EXPECT_LT(angle_between(body_attitude(s["q"]), v->at("q")), 1e-5);
  }
  EXPECT_EQ(matched, static_cast<int>(px4("vehicle_attitude")["samples"].size()));
  matched = 0;
  for (const auto& s : px4("vehicle_angular_velocity")["samples"]) {
    const Record* v = project("vehicle_state", s);
    if (v == nullptr) continue;
    ++matched;
    const Eigen::Vector3d w = body_rates(num(s["xyz"][0]), num(s["xyz"][1]), num(s["xyz"][2]));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(w[i], v->at("angular_velocity_radps")[i], 1e-5);
  }
  EXPECT_EQ(matched, static_cast<int>(px4("vehicle_angular_velocity")["samples"].size()));
  // A tail-sitter on the ground (nose up) reads level in PX4's convention: the first attitude
  // of the aligned estimator.
  bool found = false;
  for (const auto& s : px4("vehicle_attitude")["samples"]) {
    const Record* v = project("vehicle_state", s);
    if (v == nullptr || v->at("attitude_valid")[0] == 0.0) continue;
    const json& q = s["q"];
    const double pitch = std::asin(2.0 * (num(q[0]) * num(q[2]) - num(q[3]) * num(q[1])));
    EXPECT_LT(std::abs(pitch), 10.0 * M_PI / 180.0);
    found = true;
    break;
  }
  EXPECT_TRUE(found);
}

void Px4Log::check_setpoints_and_motors() {
  const double motor_max_n = param("VEH_MOT_MAX_N");
  int matched = 0;
  for (const auto& s : px4("vehicle_rates_setpoint")["samples"]) {
    const Record* r = project("rate_setpoint", s);
    if (r == nullptr) continue;
    ++matched;
    const Eigen::Vector3d w = body_rates(num(s["roll"]), num(s["pitch"]), num(s["yaw"]));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(w[i], r->at("angular_velocity_radps")[i], 1e-6);
    EXPECT_NEAR(-num(s["thrust_body"][2]) * 4.0 * motor_max_n, r->at("thrust_n")[0], 1e-4);
  }
  EXPECT_EQ(matched, static_cast<int>(px4("vehicle_rates_setpoint")["samples"].size()));
  matched = 0;
  for (const auto& s : px4("vehicle_attitude_setpoint")["samples"]) {
    const Record* c = project("mpc_command", s);
    if (c == nullptr) continue;
    ++matched;
    EXPECT_LT(angle_between(body_attitude(s["q_d"]), c->at("q_predicted")), 1e-5);
    EXPECT_NEAR(body_attitude(s["q_d"]).norm(), 1.0, 1e-4);
  }
  EXPECT_EQ(matched, static_cast<int>(px4("vehicle_attitude_setpoint")["samples"].size()));
  check_position_setpoint();
  matched = 0;
  int armed = 0;
  for (const auto& s : px4("actuator_motors")["samples"]) {
    const Record* m = project("motor_thrust", s);
    if (m == nullptr) continue;
    ++matched;
    const bool is_armed = m->at("armed")[0] != 0.0;
    armed += is_armed ? 1 : 0;
    for (int i = 0; i < 4; ++i) {
      if (is_armed) {
        EXPECT_NEAR(num(s["control"][i]) * motor_max_n, m->at("thrust_n")[i], 1e-4);
      } else {
        EXPECT_TRUE(s["control"][i].is_null());  // NaN: stopped, as PX4 logs a disarmed motor
      }
    }
    for (int i = 4; i < 12; ++i) EXPECT_TRUE(s["control"][i].is_null());
  }
  EXPECT_EQ(matched, static_cast<int>(px4("actuator_motors")["samples"].size()));
  EXPECT_GT(armed, 0);
}

// The reference the MPC tracks, at 10 Hz (PX4's profile); moving in the mission.
void Px4Log::check_position_setpoint() {
  const json& sp = px4("vehicle_local_position_setpoint")["samples"];
  int matched = 0, moving = 0;
  for (const auto& s : sp) {
    const Record* r = project("trajectory_reference", s);
    if (r == nullptr) continue;
    ++matched;
    const char* pos[] = {"x", "y", "z"};
    const char* vel[] = {"vx", "vy", "vz"};
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(num(s[pos[i]]), r->at("position_m")[i],
                  1e-5 + 1e-6 * std::abs(r->at("position_m")[i]));
      EXPECT_NEAR(num(s[vel[i]]), r->at("velocity_mps")[i], 1e-5);
      EXPECT_NEAR(num(s["acceleration"][i]), r->at("acceleration_mps2")[i], 1e-5);
      EXPECT_TRUE(s["thrust"][i].is_null());  // NaN: the stack commands rates, not thrust
    }
    EXPECT_TRUE(s["yawspeed"].is_null());
    EXPECT_LE(std::abs(num(s["yaw"])), M_PI + 1e-6);
    moving += std::hypot(num(s["vx"]), num(s["vy"])) > 5.0 ? 1 : 0;
  }
  EXPECT_EQ(matched, static_cast<int>(sp.size()));
  EXPECT_GT(moving, 0);
  ASSERT_GT(sp.size(), 2u);
  const double span_s =
      (sp.back()["timestamp"].get<double>() - sp.front()["timestamp"].get<double>()) * 1e-6;
  EXPECT_NEAR(static_cast<double>(sp.size() - 1) / span_s, 10.0, 0.5);
}

void Px4Log::check_gps() {
  const json& lp = px4("vehicle_local_position")["samples"].front();
  const apflight::geo::LocalProjection home(num(lp["ref_lat"]), num(lp["ref_lon"]));
  ASSERT_TRUE(home.valid());
  int matched = 0;
  for (const auto& s : px4("vehicle_gps_position")["samples"]) {
    const Record* g = project("sensor_gnss", s);
    if (g == nullptr) continue;
    ++matched;
    double n = 0, e = 0;
    home.to_local({num(s["latitude_deg"]), num(s["longitude_deg"])}, &n, &e);
    EXPECT_NEAR(n, g->at("position_m")[0], 1e-3);
    EXPECT_NEAR(e, g->at("position_m")[1], 1e-3);
    EXPECT_NEAR(num(s["altitude_msl_m"]), num(lp["ref_alt"]) - g->at("position_m")[2], 1e-3);
    EXPECT_NEAR(num(s["vel_n_m_s"]), g->at("velocity_mps")[0], 1e-6);
  }
  EXPECT_GT(matched, 0);
  EXPECT_EQ(matched, static_cast<int>(px4("vehicle_gps_position")["samples"].size()));
}

// The simulated 4S pack over the flight: it sags under load and recovers at rest, its charge
// falls, and the mAh drawn are the current integrated over time.
void Px4Log::check_battery() {
  const json& b = px4("battery_status")["samples"];
  ASSERT_GT(b.size(), 10u);
  double integrated_mah = 0.0, max_current_a = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const json& s = b[i];
    EXPECT_TRUE(s["connected"].get<bool>());
    EXPECT_GT(num(s["voltage_v"]), 4 * 3.3);
    EXPECT_LE(num(s["voltage_v"]), 16.8);
    max_current_a = std::max(max_current_a, num(s["current_a"]));
    if (i == 0) continue;
    const json& p = b[i - 1];
    EXPECT_LE(num(s["remaining"]), num(p["remaining"]));
    const double dt_s = (num(s["timestamp"]) - num(p["timestamp"])) * 1e-6;
    integrated_mah += 0.5 * (num(s["current_a"]) + num(p["current_a"])) * dt_s / 3.6;
  }
  const double drawn_mah = num(b.back()["discharged_mah"]) - num(b.front()["discharged_mah"]);
  EXPECT_NEAR(drawn_mah, integrated_mah, 0.05 * drawn_mah);
  EXPECT_GT(max_current_a, 10.0);  // the motors in flight, not only the avionics
  EXPECT_LT(num(b.back()["remaining"]), num(b.front()["remaining"]));
}

void Px4Log::check_status() {
  // commander NAV_* -> PX4 NAVIGATION_STATE_*: hold/idle -> AUTO_LOITER, take-off, mission, land.
  const std::map<int, int> px4_mode = {{0, 4}, {1, 4}, {2, 17}, {3, 4}, {4, 3}, {5, 18}};
  std::set<int> modes, types;
  bool to_fw = false, to_mc = false;
  int matched = 0;
  const json& status = px4("vehicle_status")["samples"];
  for (std::size_t i = 0; i < status.size(); ++i) {
    const json& s = status[i];
    EXPECT_TRUE(s["is_vtol"].get<bool>());
    EXPECT_TRUE(s["is_vtol_tailsitter"].get<bool>());
    modes.insert(s["nav_state"].get<int>());
    types.insert(s["vehicle_type"].get<int>());
    const bool transition = s["in_transition_mode"].get<bool>();
    to_fw |= transition && s["in_transition_to_fw"].get<bool>();
    to_mc |= transition && !s["in_transition_to_fw"].get<bool>();
    if (transition) {
      EXPECT_EQ(s["nav_state"].get<int>(), 3);  // transitions fly in the mission
    }
    // A VTOL-state change published in the tick of a commander message not yet seen is
    // followed by the status of that message, with the same timestamp: compare that one.
    if (i + 1 < status.size() && status[i + 1]["timestamp"] == s["timestamp"]) continue;
    const Record* c = project("commander_status", s);
    if (c == nullptr) continue;  // a VTOL-state change between commander messages
    ++matched;
    EXPECT_EQ(s["nav_state"].get<int>(), px4_mode.at(static_cast<int>(c->at("nav_state")[0])));
    EXPECT_EQ(s["arming_state"].get<int>(), c->at("armed")[0] != 0.0 ? 2 : 1);
  }
  EXPECT_GT(matched, 0);
  EXPECT_EQ(modes, (std::set<int>{3, 4, 17, 18}));
  EXPECT_EQ(types, (std::set<int>{1, 2}));  // rotary wing and fixed wing
  EXPECT_TRUE(to_fw);
  EXPECT_TRUE(to_mc);
}

TEST(Px4Log, DefaultFlightLogsPx4TopicsThatMatchTheProjectTopics) {
  ASSERT_TRUE(Px4Log::load());
  {
    SCOPED_TRACE("topics and PX4 field names");
    Px4Log::check_topics_and_field_names();
  }
  {
    SCOPED_TRACE("vehicle_local_position, vehicle_attitude, vehicle_angular_velocity");
    Px4Log::check_estimate_topics();
  }
  {
    SCOPED_TRACE("vehicle_rates_setpoint, vehicle_attitude_setpoint, actuator_motors");
    Px4Log::check_setpoints_and_motors();
  }
  {
    SCOPED_TRACE("vehicle_gps_position");
    Px4Log::check_gps();
  }
  {
    SCOPED_TRACE("vehicle_status");
    Px4Log::check_status();
  }
  {
    SCOPED_TRACE("battery_status");
    Px4Log::check_battery();
  }
}

// A pack too small for the flight: the commander warns once at BAT_LOW_THR and once at
// BAT_CRIT_THR; the warnings are in the log (and so on STATUSTEXT and DDS log_message).
TEST(Px4Log, LowBatteryIsWarnedOnceAtEachLevel) {
  const apflight::test_support::FlightRun f =
      apflight::test_support::fly("battery_low", "--scenario hover --param SIM_BAT_CAP=60");
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  std::string out;
  ASSERT_EQ(apflight::test_support::run_command(std::string("node ") + src +
                                                    "/tools/ulog_reader/dump_ulog.js " + f.out_dir +
                                                    "/flight_000.ulg",
                                                &out),
            0)
      << out;
  const json dump = json::parse(out.substr(0, out.find('\n')), nullptr, false);
  ASSERT_TRUE(dump.is_object()) << out;
  int low = 0, critical = 0;
  for (const auto& l : dump["logs"]) {
    const std::string m = l["message"].get<std::string>();
    low += m.rfind("battery low: ", 0) == 0 ? 1 : 0;
    critical += m.rfind("battery critical: ", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(low, 1) << dump["logs"].dump();
  EXPECT_EQ(critical, 1) << dump["logs"].dump();
}

}  // namespace
