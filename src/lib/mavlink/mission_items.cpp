// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/mission_items.hpp"

#include <cmath>
#include <cstdio>

#include "geo/local_projection.hpp"
#include "mavlink/mav_enums.hpp"

namespace apflight::mavlink {

namespace {

constexpr double kMaxHold_s = 3600.0;
constexpr double kMaxCorridorHalfWidth_m = 100.0;
constexpr double kMaxSpeed_mps = 40.0;

MissionConversion refuse(uint8_t result, int item, const char* why) {
  MissionConversion c;
  c.result = result;
  c.bad_item = item;
  char text[160];
  if (item >= 0) {
    std::snprintf(text, sizeof text, "mission item %d: %s", item, why);
  } else {
    std::snprintf(text, sizeof text, "mission: %s", why);
  }
  c.reason = text;
  return c;
}

uint8_t invalid_param(int n) {
  return static_cast<uint8_t>(kMissionInvalidParam1 + n - 1);
}

bool global_frame(uint8_t frame) {
  return relative_altitude(frame) || frame == kFrameGlobal || frame == kFrameGlobalInt;
}

// One point of the route, as the scenario lists it.
struct Point {
  double lat_deg = 0.0, lon_deg = 0.0, alt_amsl_m = 0.0;
  double hold_s = 0.0, corridor_half_width_m = 0.0, speed_mps = 0.0;  // 0: the default
};

// Reads the position of a point item: ok, or the refusal.
MissionConversion read_position(const MissionItemInt& it, int index, const Home& home, Point* p) {
  if (!global_frame(it.frame)) {
    return refuse(kMissionUnsupportedFrame, index,
                  "frame must be MAV_FRAME_GLOBAL_RELATIVE_ALT_INT or GLOBAL_INT");
  }
  p->lat_deg = it.x * 1e-7;
  p->lon_deg = it.y * 1e-7;
  if (!(std::fabs(p->lat_deg) <= 90.0)) return refuse(invalid_param(5), index, "latitude");
  if (!(std::fabs(p->lon_deg) <= 180.0)) return refuse(invalid_param(6), index, "longitude");
  if (!std::isfinite(it.z)) return refuse(invalid_param(7), index, "altitude is not a number");
  const double z = static_cast<double>(it.z);
  p->alt_amsl_m = relative_altitude(it.frame) ? home.altitude_m + z : z;
  MissionConversion ok;
  ok.ok = true;
  return ok;
}

// A value in [lo, hi] (NaN fails).
bool within(float value, double lo, double hi) {
  const double v = static_cast<double>(value);
  return v >= lo && v <= hi;
}

void append_point(const Point& p, std::string* yaml) {
  char line[200];
  int n = std::snprintf(line, sizeof line, "    - {lat_deg: %.7f, lon_deg: %.7f, alt_m: %.3f",
                        p.lat_deg, p.lon_deg, p.alt_amsl_m);
  if (p.hold_s > 0.0) n += std::snprintf(line + n, sizeof line - n, ", hold_s: %.3f", p.hold_s);
  if (p.corridor_half_width_m > 0.0) {
    n += std::snprintf(line + n, sizeof line - n, ", corridor_half_width_m: %.3f",
                       p.corridor_half_width_m);
  }
  if (p.speed_mps > 0.0) std::snprintf(line + n, sizeof line - n, ", speed_mps: %.3f", p.speed_mps);
  *yaml += line;
  *yaml += "}\n";
}

std::string scenario_text(const Eigen::Vector3d& start_ned_m, double speed_mps, const Home& home,
                          const std::string& points) {
  char head[400];
  std::snprintf(head, sizeof head,
                "name: mavlink_mission\n"
                "start_ned_m: [%.3f, %.3f, %.3f]\n"
                "speed_mps: %.3f\n"
                "path:\n"
                "  type: waypoints\n"
                "  home: {lat_deg: %.7f, lon_deg: %.7f, alt_m: %.3f}\n"
                "  waypoints:\n",
                start_ned_m.x(), start_ned_m.y(), start_ned_m.z(), speed_mps, home.latitude_deg,
                home.longitude_deg, home.altitude_m);
  return head + points;
}

}  // namespace

MissionConversion mission_to_scenario(const MissionItemInt* items, std::size_t count,
                                      const Home& home,
                                      const std::optional<Eigen::Vector3d>& start_ned_m) {
  std::string points;
  int point_count = 0;
  double takeoff_height_m = 0.0, first_height_m = 0.0;
  double cruise_mps = kDefaultMissionSpeed_mps, speed_mps = 0.0;
  bool land_at_end = false;
  bool have_cruise = false;
  Point last;
  int32_t last_x = 0, last_y = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const MissionItemInt& it = items[i];
    const int k = static_cast<int>(i);
    if (land_at_end) return refuse(kMissionInvalid, k, "NAV_LAND must be the last item");
    Point p;
    switch (it.command) {
      case kCmdNavTakeoff:
        if (point_count > 0)
          return refuse(kMissionInvalid, k, "NAV_TAKEOFF must come before the first point");
        if (!within(it.z, 0.5, 120.0) || !relative_altitude(it.frame))
          return refuse(invalid_param(7), k, "take-off height must be 0.5 .. 120 m above home");
        takeoff_height_m = static_cast<double>(it.z);
        continue;
      case kCmdDoChangeSpeed:
        if (it.param2 == -1.0F) continue;  // -1: no change
        if (!within(it.param2, 0.1, kMaxSpeed_mps))
          return refuse(invalid_param(2), k, "speed must be 0.1 .. 40 m/s");
        // The first sets the cruise speed; any later one the limit of the points after it.
        if (point_count == 0 && !have_cruise) {
          cruise_mps = static_cast<double>(it.param2);
          have_cruise = true;
        } else {
          speed_mps = static_cast<double>(it.param2);
        }
        continue;
      case kCmdNavWaypoint:
        if (!within(it.param1, 0.0, kMaxHold_s))
          return refuse(invalid_param(1), k, "hold time must be 0 .. 3600 s");
        if (!within(it.param2, 0.0, kMaxCorridorHalfWidth_m))
          return refuse(invalid_param(2), k, "acceptance radius must be 0 .. 100 m");
        p.hold_s = static_cast<double>(it.param1);
        p.corridor_half_width_m = static_cast<double>(it.param2);
        break;
      case kCmdNavLoiterTime:
        if (!within(it.param1, 0.0, kMaxHold_s))
          return refuse(invalid_param(1), k, "loiter time must be 0 .. 3600 s");
        p.hold_s = static_cast<double>(it.param1);
        break;
      case kCmdNavLand:
        land_at_end = true;
        if ((it.x == 0 && it.y == 0) || (point_count > 0 && it.x == last_x && it.y == last_y)) {
          if (point_count == 0) return refuse(kMissionInvalid, k, "NAV_LAND without a point");
          continue;  // at the previous point
        }
        break;
      default: {
        char why[80];
        std::snprintf(why, sizeof why, "MAV_CMD %u is not supported", it.command);
        return refuse(kMissionUnsupported, k, why);
      }
    }
    const MissionConversion pos = read_position(it, k, home, &p);
    if (!pos.ok) return pos;
    if (it.command == kCmdNavLand) p.alt_amsl_m = last.alt_amsl_m;  // lands from its hover
    p.speed_mps = speed_mps;
    if (point_count++ == 0) first_height_m = p.alt_amsl_m - home.altitude_m;
    append_point(p, &points);
    last = p;
    last_x = it.x;
    last_y = it.y;
  }
  if (point_count == 0) return refuse(kMissionInvalid, -1, "no waypoint");
  MissionConversion c;
  c.ok = true;
  c.result = kMissionAccepted;
  c.land_at_end = land_at_end;
  const double start_height_m = takeoff_height_m > 0.0 ? takeoff_height_m : first_height_m;
  c.scenario_yaml = scenario_text(start_ned_m.value_or(Eigen::Vector3d(0.0, 0.0, -start_height_m)),
                                  cruise_mps, home, points);
  return c;
}

namespace {

MissionItemInt change_speed(double speed_mps) {
  MissionItemInt it{};
  it.command = kCmdDoChangeSpeed;
  it.param1 = 1.0F;  // ground speed
  it.param2 = static_cast<float>(speed_mps);
  it.param3 = -1.0F;  // throttle: no change
  return it;
}

MissionItemInt waypoint_item(const planner::WaypointSpec& w,
                             const geo::LocalProjection& projection) {
  const geo::LatLonDeg ll = projection.to_global(w.position_ned_m.x(), w.position_ned_m.y());
  MissionItemInt it{};
  it.command = kCmdNavWaypoint;
  it.frame = kFrameGlobalRelativeAltInt;
  it.autocontinue = 1;
  it.param1 = static_cast<float>(w.hold_s);
  it.param2 = static_cast<float>(w.corridor_half_width_m.value_or(0.0));
  it.x = static_cast<int32_t>(std::lround(ll.lat_deg * 1e7));
  it.y = static_cast<int32_t>(std::lround(ll.lon_deg * 1e7));
  it.z = static_cast<float>(-w.position_ned_m.z());  // above home
  return it;
}

}  // namespace

std::size_t scenario_to_mission_items(const planner::Scenario& s, const Home& home,
                                      MissionItemInt* out, std::size_t max_items) {
  if (s.path.type != planner::PathType::kWaypoints || s.path.waypoints.empty()) return 0;
  const geo::LocalProjection projection(home.latitude_deg, home.longitude_deg);
  std::size_t n = 0;
  bool fits = true;
  auto put = [&](MissionItemInt it) {
    if (n >= max_items) {
      fits = false;
      return;
    }
    it.seq = static_cast<uint16_t>(n);
    out[n++] = it;
  };
  put(change_speed(s.speed_mps));
  double speed_mps = s.speed_mps;  // the limit the next point gets
  for (const planner::WaypointSpec& w : s.path.waypoints) {
    const double wanted_mps = w.speed_mps.value_or(s.speed_mps);
    if (wanted_mps != speed_mps) put(change_speed(wanted_mps));
    speed_mps = wanted_mps;
    put(waypoint_item(w, projection));
  }
  return fits ? n : 0;
}

}  // namespace apflight::mavlink
