// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/commands.hpp"

#include <cmath>

#include "geo/local_projection.hpp"
#include "mavlink/mav_enums.hpp"

namespace apflight::mavlink {

namespace {

// MAV_FRAME values whose altitude is above home.
bool relative_frame(uint8_t frame) {
  return frame == 1 /* LOCAL_NED */ || frame == 3 /* GLOBAL_RELATIVE_ALT */ ||
         frame == 6 /* GLOBAL_RELATIVE_ALT_INT */;
}

Translation accept(Action a) {
  Translation t;
  t.ok = true;
  t.action = a;
  return t;
}

Translation refuse(uint8_t result, const char* reason) {
  Translation t;
  t.result = result;
  t.reason = reason;
  return t;
}

Translation arm_disarm(const float (&p)[7]) {
  if (p[0] == 1.0F) return accept(Action::kArm);
  if (p[0] != 0.0F) return refuse(kResultDenied, "param1 must be 1 (arm) or 0 (disarm)");
  Translation t = accept(Action::kDisarm);
  t.force = p[1] == kForceDisarmMagic;
  return t;
}

Translation takeoff(const float (&p)[7], bool relative, const Home& home) {
  Translation t = accept(Action::kTakeoff);
  if (std::isfinite(p[6]) && p[6] != 0.0F) {
    const double altitude_m = static_cast<double>(p[6]);
    t.takeoff_height_m = relative ? altitude_m : altitude_m - home.altitude_m;
    if (!(t.takeoff_height_m > 0.0 && t.takeoff_height_m <= 100.0)) {
      return refuse(kResultDenied, "take-off altitude must be 0 .. 100 m above home");
    }
  }
  return t;
}

// DO_SET_MODE with MAV_MODE_FLAG_CUSTOM_MODE_ENABLED: param2 is the custom mode, which is the
// commander's state number (HEARTBEAT.custom_mode).
Translation set_mode(const float (&p)[7]) {
  if ((static_cast<int>(p[0]) & kModeFlagCustomModeEnabled) == 0) {
    return refuse(kResultDenied, "only custom modes (the commander's states) can be set");
  }
  switch (static_cast<int>(p[1])) {
    case static_cast<int>(commander::State::kHold): return accept(Action::kHold);
    case static_cast<int>(commander::State::kLand): return accept(Action::kLand);
    case static_cast<int>(commander::State::kMission): return accept(Action::kMissionStart);
    default: return refuse(kResultDenied, "mode cannot be entered by command (use arm/take-off)");
  }
}

// DO_REPOSITION to a latitude/longitude/altitude: a goto to that point about home.
Translation reposition(double lat_deg, double lon_deg, double altitude_m, bool relative,
                       const Home& home) {
  const geo::LocalProjection proj(home.latitude_deg, home.longitude_deg);
  if (!proj.valid() || !std::isfinite(lat_deg) || !std::isfinite(lon_deg) ||
      std::fabs(lat_deg) > 90.0 || std::fabs(lon_deg) > 180.0 || (lat_deg == 0 && lon_deg == 0))
    return refuse(kResultDenied, "reposition needs a latitude and a longitude");
  if (!std::isfinite(altitude_m)) return refuse(kResultDenied, "reposition needs an altitude");
  Translation t = accept(Action::kGoto);
  double north_m = 0.0, east_m = 0.0;
  proj.to_local({lat_deg, lon_deg}, &north_m, &east_m);
  const double height_m = relative ? altitude_m : altitude_m - home.altitude_m;
  t.goto_ned_m = Eigen::Vector3d(north_m, east_m, -height_m);
  return t;
}

}  // namespace

Translation translate(uint16_t command, const float (&params)[7], bool altitude_frame_relative,
                      const Home& home) {
  switch (command) {
    case kCmdComponentArmDisarm: return arm_disarm(params);
    case kCmdNavTakeoff: return takeoff(params, altitude_frame_relative, home);
    case kCmdNavLand: return accept(Action::kLand);
    case kCmdNavLoiterUnlim: return accept(Action::kHold);
    case kCmdMissionStart: return accept(Action::kMissionStart);
    case kCmdDoSetMode: return set_mode(params);
    case kCmdNavReturnToLaunch: return accept(Action::kReturn);
    case kCmdDoReposition:  // COMMAND_LONG: param5/6 latitude/longitude in degrees
      return reposition(static_cast<double>(params[4]), static_cast<double>(params[5]),
                        static_cast<double>(params[6]), altitude_frame_relative, home);
    default: return refuse(kResultUnsupported, "command not supported");
  }
}

Translation translate(const CommandLong& c, const Home& home) {
  const float p[7] = {c.param1, c.param2, c.param3, c.param4, c.param5, c.param6, c.param7};
  return translate(c.command, p, false, home);
}

Translation translate(const CommandInt& c, const Home& home) {
  // x, y are degrees * 1e7: converted here, before a float would round them to ~0.4 m.
  if (c.command == kCmdDoReposition)
    return reposition(c.x * 1e-7, c.y * 1e-7, static_cast<double>(c.z), relative_frame(c.frame),
                      home);
  const float p[7] = {
      c.param1, c.param2, c.param3, c.param4, static_cast<float>(c.x), static_cast<float>(c.y),
      c.z};
  return translate(c.command, p, relative_frame(c.frame), home);
}

}  // namespace apflight::mavlink
