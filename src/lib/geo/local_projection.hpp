// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Local North-East coordinates about a reference point <-> WGS84 latitude/longitude, with the
// azimuthal equidistant projection on a sphere (the one PX4 uses for its local frame): exact
// distances and bearings from the reference, errors below 1 mm within a few km of it.
namespace apflight::geo {

inline constexpr double kEarthRadiusM = 6371000.0;  // mean radius of the sphere

struct LatLonDeg {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

class LocalProjection {
 public:
  // lat_deg in [-90, 90], lon_deg in [-180, 180]; other (or non-finite) values make the
  // projection invalid (valid() false) and every result NaN.
  LocalProjection(double ref_lat_deg, double ref_lon_deg);

  bool valid() const { return valid_; }
  LatLonDeg reference() const { return {ref_lat_deg_, ref_lon_deg_}; }
  // North / East of the reference [m] -> latitude / longitude [deg].
  LatLonDeg to_global(double north_m, double east_m) const;
  // Latitude / longitude [deg] -> North / East of the reference [m].
  void to_local(const LatLonDeg& p, double* north_m, double* east_m) const;

 private:
  double ref_lat_deg_, ref_lon_deg_;
  double ref_lat_rad_, ref_lon_rad_, sin_lat0_, cos_lat0_;
  bool valid_;
};

}  // namespace apflight::geo
