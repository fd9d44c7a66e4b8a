// SPDX-License-Identifier: BSD-3-Clause
#include "geo/local_projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apflight::geo {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

LocalProjection::LocalProjection(double ref_lat_deg, double ref_lon_deg)
    : ref_lat_deg_(ref_lat_deg),
      ref_lon_deg_(ref_lon_deg),
      ref_lat_rad_(ref_lat_deg * kDegToRad),
      ref_lon_rad_(ref_lon_deg * kDegToRad),
      sin_lat0_(std::sin(ref_lat_rad_)),
      cos_lat0_(std::cos(ref_lat_rad_)),
      valid_(std::isfinite(ref_lat_deg) && std::isfinite(ref_lon_deg) &&
             std::abs(ref_lat_deg) <= 90.0 && std::abs(ref_lon_deg) <= 180.0) {}

LatLonDeg LocalProjection::to_global(double north_m, double east_m) const {
  if (!valid_ || !std::isfinite(north_m) || !std::isfinite(east_m)) return {kNaN, kNaN};
  const double x = north_m / kEarthRadiusM;  // angular distances on the sphere [rad]
  const double y = east_m / kEarthRadiusM;
  const double c = std::sqrt(x * x + y * y);
  if (c == 0.0) return {ref_lat_deg_, ref_lon_deg_};
  const double sin_c = std::sin(c);
  const double cos_c = std::cos(c);
  const double lat =
      std::asin(std::clamp(cos_c * sin_lat0_ + x * sin_c * cos_lat0_ / c, -1.0, 1.0));
  double lon = ref_lon_rad_ + std::atan2(y * sin_c, c * cos_lat0_ * cos_c - x * sin_lat0_ * sin_c);
  lon = std::remainder(lon, 2.0 * M_PI);  // into [-pi, pi]
  return {lat / kDegToRad, lon / kDegToRad};
}

void LocalProjection::to_local(const LatLonDeg& p, double* north_m, double* east_m) const {
  if (!valid_ || !std::isfinite(p.lat_deg) || !std::isfinite(p.lon_deg)) {
    *north_m = *east_m = kNaN;
    return;
  }
  const double lat = p.lat_deg * kDegToRad;
  const double dlon = p.lon_deg * kDegToRad - ref_lon_rad_;
  const double sin_lat = std::sin(lat);
  const double cos_lat = std::cos(lat);
  const double cos_dlon = std::cos(dlon);
  const double c =
      std::acos(std::clamp(sin_lat0_ * sin_lat + cos_lat0_ * cos_lat * cos_dlon, -1.0, 1.0));
  const double k = c > 0.0 ? c / std::sin(c) : 1.0;
  *north_m = k * (cos_lat0_ * sin_lat - sin_lat0_ * cos_lat * cos_dlon) * kEarthRadiusM;
  *east_m = k * cos_lat * std::sin(dlon) * kEarthRadiusM;
}

}  // namespace apflight::geo
