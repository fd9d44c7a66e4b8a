// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apflight::hitl {

namespace {

constexpr uint16_t kUnknownAccuracy = std::numeric_limits<uint16_t>::max();
constexpr double kPaPerHpa = 100.0;

bool all(uint32_t fields, uint32_t mask) {
  return (fields & mask) == mask;
}

uint16_t accuracy_cm(float std_m) {
  if (!std::isfinite(std_m) || std_m < 0.0f) return kUnknownAccuracy;
  return static_cast<uint16_t>(
      std::min<double>(std::lround(static_cast<double>(std_m) * 100.0), kUnknownAccuracy - 1));
}

float accuracy_m(uint16_t cm) {
  return cm == kUnknownAccuracy ? std::numeric_limits<float>::infinity()
                                : static_cast<float>(cm) * 0.01f;
}

int16_t speed_cmps(float v_mps) {
  const double cm = std::clamp(std::round(static_cast<double>(v_mps) * 100.0), -32767.0, 32767.0);
  return static_cast<int16_t>(std::isfinite(cm) ? cm : 0.0);
}

}  // namespace

mavlink::HilSensor encode_sensor(const SensorReading& r) {
  mavlink::HilSensor m{};
  m.time_usec = r.time_us;
  if (r.has_imu) {
    m.xacc = r.accel_mps2.x();
    m.yacc = r.accel_mps2.y();
    m.zacc = r.accel_mps2.z();
    m.xgyro = r.gyro_radps.x();
    m.ygyro = r.gyro_radps.y();
    m.zgyro = r.gyro_radps.z();
    m.fields_updated |= kFieldsImu;
  }
  if (r.has_mag) {
    m.xmag = r.field_gauss.x();
    m.ymag = r.field_gauss.y();
    m.zmag = r.field_gauss.z();
    m.fields_updated |= kFieldsMag;
  }
  if (r.has_baro) {
    m.abs_pressure = static_cast<float>(static_cast<double>(r.pressure_pa) / kPaPerHpa);
    m.pressure_alt = r.altitude_m;
    m.temperature = r.temperature_c;
    m.fields_updated |= kFieldsBaro;
  }
  return m;
}

bool decode_sensor(const mavlink::HilSensor& m, SensorReading* r) {
  *r = SensorReading{};
  r->time_us = m.time_usec;
  bool ok = true;
  if (all(m.fields_updated, kFieldsImu)) {
    r->accel_mps2 = {m.xacc, m.yacc, m.zacc};
    r->gyro_radps = {m.xgyro, m.ygyro, m.zgyro};
    r->has_imu = r->accel_mps2.allFinite() && r->gyro_radps.allFinite();
    ok = ok && r->has_imu;
  }
  if (all(m.fields_updated, kFieldsMag)) {
    r->field_gauss = {m.xmag, m.ymag, m.zmag};
    r->has_mag = r->field_gauss.allFinite();
    ok = ok && r->has_mag;
  }
  if (all(m.fields_updated, kFieldsBaro)) {
    r->pressure_pa = static_cast<float>(static_cast<double>(m.abs_pressure) * kPaPerHpa);
    r->altitude_m = m.pressure_alt;
    r->temperature_c = m.temperature;
    r->has_baro = std::isfinite(r->pressure_pa) && r->pressure_pa > 0.0f &&
                  std::isfinite(r->altitude_m) && std::isfinite(r->temperature_c);
    ok = ok && r->has_baro;
  }
  return ok;
}

mavlink::HilGps encode_gnss(const GnssReading& g, const Home& home) {
  mavlink::HilGps m{};
  m.time_usec = g.time_us;
  const geo::LatLonDeg ll = home.projection.to_global(g.position_ned_m.x(), g.position_ned_m.y());
  m.lat = static_cast<int32_t>(std::lround(ll.lat_deg * 1e7));
  m.lon = static_cast<int32_t>(std::lround(ll.lon_deg * 1e7));
  m.alt = static_cast<int32_t>(std::lround((home.altitude_m - g.position_ned_m.z()) * 1000.0));
  m.eph = accuracy_cm(g.horizontal_std_m);
  m.epv = accuracy_cm(g.vertical_std_m);
  m.vn = speed_cmps(g.velocity_ned_mps.x());
  m.ve = speed_cmps(g.velocity_ned_mps.y());
  m.vd = speed_cmps(g.velocity_ned_mps.z());
  const float ground_mps = g.velocity_ned_mps.head<2>().norm();
  m.vel = static_cast<uint16_t>(
      std::clamp(std::lround(static_cast<double>(ground_mps) * 100.0), 0L, 65534L));
  const double cog_deg =
      static_cast<double>(std::atan2(g.velocity_ned_mps.y(), g.velocity_ned_mps.x())) * 180.0 /
      M_PI;
  m.cog = static_cast<uint16_t>(std::lround((cog_deg < 0.0 ? cog_deg + 360.0 : cog_deg) * 100.0) %
                                36000);
  m.fix_type = g.fix_type;
  m.satellites_visible = g.satellites;
  return m;
}

bool decode_gnss(const mavlink::HilGps& m, const Home& home, GnssReading* g) {
  *g = GnssReading{};
  const double lat_deg = m.lat * 1e-7;
  const double lon_deg = m.lon * 1e-7;
  if (std::abs(lat_deg) > 90.0 || std::abs(lon_deg) > 180.0 || !home.projection.valid())
    return false;
  double north_m = 0.0, east_m = 0.0;
  home.projection.to_local({lat_deg, lon_deg}, &north_m, &east_m);
  g->time_us = m.time_usec;
  g->position_ned_m = {north_m, east_m, home.altitude_m - m.alt * 1e-3};
  g->velocity_ned_mps = Eigen::Vector3f(m.vn, m.ve, m.vd) * 0.01f;
  g->horizontal_std_m = accuracy_m(m.eph);
  g->vertical_std_m = accuracy_m(m.epv);
  g->fix_type = m.fix_type;
  g->satellites = m.satellites_visible;
  return g->position_ned_m.allFinite();
}

}  // namespace apflight::hitl
