// SPDX-License-Identifier: BSD-3-Clause
#include "geo/local_projection.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace apflight::geo {
namespace {

TEST(LocalProjection, ReferenceMapsToItself) {
  const LocalProjection p(47.397742, 8.545594);
  ASSERT_TRUE(p.valid());
  const LatLonDeg g = p.to_global(0.0, 0.0);
  EXPECT_DOUBLE_EQ(g.lat_deg, 47.397742);
  EXPECT_DOUBLE_EQ(g.lon_deg, 8.545594);
}

TEST(LocalProjection, NorthAndEastDistancesFollowTheSphere) {
  const LocalProjection p(47.397742, 8.545594);
  // 1000 m north: 1000 / R rad of latitude, longitude unchanged.
  const LatLonDeg n = p.to_global(1000.0, 0.0);
  EXPECT_NEAR(n.lat_deg - 47.397742, 1000.0 / kEarthRadiusM * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(n.lon_deg, 8.545594, 1e-12);
  // 1000 m east: longitude grows by about 1000 / (R cos lat), latitude barely moves.
  const LatLonDeg e = p.to_global(0.0, 1000.0);
  const double expected_dlon = 1000.0 / (kEarthRadiusM * std::cos(47.397742 * M_PI / 180.0));
  EXPECT_NEAR((e.lon_deg - 8.545594) * M_PI / 180.0, expected_dlon, 1e-9);
  EXPECT_LT(e.lat_deg, 47.397742);  // a great circle heading east bends towards the equator
  EXPECT_GT(e.lat_deg, 47.397742 - 1e-4);
}

TEST(LocalProjection, RoundTripWithinAMillimetre) {
  const LocalProjection p(-33.9, 151.2);
  for (double n : {-2500.0, -3.0, 0.5, 700.0, 4000.0}) {
    for (double e : {-4000.0, -0.25, 12.0, 3000.0}) {
      double n2 = 0, e2 = 0;
      p.to_local(p.to_global(n, e), &n2, &e2);
      EXPECT_NEAR(n2, n, 1e-3);
      EXPECT_NEAR(e2, e, 1e-3);
    }
  }
}

TEST(LocalProjection, LongitudeWrapsAtTheAntimeridian) {
  const LocalProjection p(0.0, 179.9999);
  const LatLonDeg g = p.to_global(0.0, 100.0);  // ~0.0009 deg east: past 180
  EXPECT_LT(g.lon_deg, -179.99);
}

TEST(LocalProjection, BadReferenceOrInputGivesNaN) {
  const LocalProjection bad(91.0, 0.0);
  EXPECT_FALSE(bad.valid());
  EXPECT_TRUE(std::isnan(bad.to_global(1.0, 1.0).lat_deg));
  EXPECT_FALSE(LocalProjection(std::nan(""), 0.0).valid());
  EXPECT_FALSE(LocalProjection(0.0, 181.0).valid());
  const LocalProjection ok(10.0, 10.0);
  EXPECT_TRUE(std::isnan(ok.to_global(std::nan(""), 0.0).lon_deg));
  double n = 0, e = 0;
  ok.to_local({std::nan(""), 1.0}, &n, &e);
  EXPECT_TRUE(std::isnan(n));
  EXPECT_TRUE(std::isnan(e));
}

}  // namespace
}  // namespace apflight::geo
