#include "gps2vsl/core/heading.hpp"
#include "test_data.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <cmath>

using namespace gps2vsl;

namespace {
LatLon move(const LatLon& p, double azimuth_deg, double d_m) {
  double lat, lon;
  GeographicLib::Geodesic::WGS84().Direct(p.lat_deg, p.lon_deg, azimuth_deg, d_m, lat, lon);
  return {lat, lon};
}
const LatLon kStart{36.0, -86.6};
}  // namespace

TEST(Heading, CardinalDirectionsInRadians) {
  for (double azi : {0.0, 45.0, 90.0, 135.0, 180.0, 270.0, 315.0}) {
    HeadingEstimator h;
    h.update(kStart);
    EXPECT_TRUE(h.update(move(kStart, azi, 30.0)));
    ASSERT_TRUE(h.valid());
    // Radians, in [0, 2 pi): a degrees value would be off by far more than this.
    EXPECT_NEAR(std::cos(h.heading_rad() - azi * kPi / 180), 1.0, 1e-6) << azi;
    EXPECT_GE(h.heading_rad(), 0.0);
    EXPECT_LT(h.heading_rad(), 2 * kPi);
  }
}

TEST(Heading, HeldWhileStoppedWithGpsNoise) {
  HeadingEstimator h;
  LatLon p = kStart;
  h.update(p);
  p = move(p, 120.0, 40.0);
  ASSERT_TRUE(h.update(p));
  const double before = h.heading_rad();
  // Stopped: fixes jitter by up to 3 m in every direction for a minute.
  for (int i = 0; i < 60; ++i) EXPECT_FALSE(h.update(move(p, i * 37.0, 3.0)));
  EXPECT_DOUBLE_EQ(h.heading_rad(), before);
}

TEST(Heading, NeedsMinimumDistanceAndAccumulatesSmallSteps) {
  HeadingEstimator h({15.0});
  LatLon p = kStart;
  h.update(p);
  for (int i = 0; i < 3; ++i) {
    p = move(p, 300.0, 4.0);  // 4 m steps: crawling in a jam
    EXPECT_FALSE(h.update(p));
  }
  EXPECT_FALSE(h.valid());
  p = move(p, 300.0, 4.0);  // 16 m from the anchor now
  EXPECT_TRUE(h.update(p));
  EXPECT_NEAR(h.heading_rad(), 300.0 * kPi / 180, 1e-3);
}

TEST(Heading, ClassifyAgainstRoadBearing) {
  const double road = 135.0 * kPi / 180;  // I-24 eastbound runs south-east
  const double max = 60.0 * kPi / 180;
  EXPECT_EQ(classify_direction(road, road, max), Direction::East);
  EXPECT_EQ(classify_direction(road + kPi, road, max), Direction::West);
  EXPECT_EQ(classify_direction(road + 0.9, road, max), Direction::East);    // 52 degrees off
  EXPECT_EQ(classify_direction(road + kPi / 2, road, max), Direction::Unknown);  // across the road
  // Wrap-around: heading 350 deg against a road bearing of 10 deg is 20 deg off.
  EXPECT_EQ(classify_direction(350.0 * kPi / 180, 10.0 * kPi / 180, max), Direction::East);
  EXPECT_NEAR(angle_diff_rad(350.0 * kPi / 180, 10.0 * kPi / 180), -20.0 * kPi / 180, 1e-12);
}
