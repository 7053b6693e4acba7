#include "test_data.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace gps2vsl;
using namespace gps2vsl::test;

TEST(Corridor, RealDataLoads) {
  const auto line = real_line();
  EXPECT_EQ(line.size(), 2800u);
  EXPECT_DOUBLE_EQ(line.first_mile_marker(), 53.0);
  EXPECT_DOUBLE_EQ(line.last_mile_marker(), 80.99);
  const auto gantries = real_gantries();
  EXPECT_EQ(gantries.all().size(), 67u);
  EXPECT_EQ(gantries.in_travel_order(Direction::East).size(), 33u);
  EXPECT_EQ(gantries.in_travel_order(Direction::West).size(), 34u);
  EXPECT_EQ(real_fence().polygon().size(), 41u);
}

TEST(Corridor, GantriesProjectToTheirMileMarkerInsideTheFence) {
  const auto line = real_line();
  const auto fence = real_fence();
  const auto gantries = real_gantries();
  for (const auto& g : gantries.all()) {
    const auto p = line.project(g.position);
    EXPECT_NEAR(p.mile_marker, g.mile_marker, 1e-3) << g.id;
    EXPECT_LT(p.lateral_m, 1.0) << g.id;
    EXPECT_TRUE(fence.contains(g.position)) << "gantry " << g.id << " outside the corridor polygon";
  }
}

TEST(Corridor, ProjectionOfAnOffsetPointKeepsMileMarkerAndMeasuresOffset) {
  const auto line = real_line();
  const auto at = line.position(60.0);
  const auto p0 = line.project(at);
  // 30 m perpendicular to the road (road bearing + 90 degrees).
  double lat, lon;
  GeographicLib::Geodesic::WGS84().Direct(at.lat_deg, at.lon_deg, p0.road_bearing_rad * 180 / kPi + 90, 30.0, lat, lon);
  const auto p = line.project({lat, lon});
  EXPECT_NEAR(p.mile_marker, 60.0, 0.002);
  EXPECT_NEAR(p.lateral_m, 30.0, 0.5);
}

TEST(Corridor, RoadBearingIsSoutheastForIncreasingMileMarker) {
  // MM 53 lies near Nashville (north-west), MM 70 south-east of it: eastbound heads roughly SE.
  const auto line = real_line();
  const double b = line.project(line.position(60.0)).road_bearing_rad;
  EXPECT_GT(b, kPi / 2);  // between east (pi/2) and south (pi)
  EXPECT_LT(b, kPi);
  // Consistent with the geodesic azimuth from MM 59.9 to 60.1 (degrees converted).
  const auto a = line.position(59.9), c = line.position(60.1);
  double s, azi1, azi2;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat_deg, a.lon_deg, c.lat_deg, c.lon_deg, s, azi1, azi2);
  EXPECT_NEAR(std::cos(b - azi1 * kPi / 180), 1.0, 0.01);
  // The line's points are 0.01 mile apart by label; geodesically 1.7 % less here.
  EXPECT_NEAR(s, 0.2 * kMetersPerMile, 0.03 * 0.2 * kMetersPerMile);
}

TEST(Corridor, FenceExcludesNashvilleDowntownAndFarPoints) {
  const auto fence = real_fence();
  EXPECT_FALSE(fence.contains({36.1627, -86.7816}));  // downtown Nashville
  EXPECT_FALSE(fence.contains({35.8456, -86.3903}));  // Murfreesboro, beyond MM 80
  EXPECT_FALSE(fence.contains({0.0, 0.0}));
  EXPECT_FALSE(fence.contains({std::nan(""), -86.6}));
  // A point 2 km off the road at MM 60 is outside; on the road it is inside.
  const auto line = real_line();
  const auto at = line.position(60.0);
  EXPECT_TRUE(fence.contains(at));
  double lat, lon;
  GeographicLib::Geodesic::WGS84().Direct(at.lat_deg, at.lon_deg, 45.0, 2000.0, lat, lon);
  EXPECT_FALSE(fence.contains({lat, lon}));
}

TEST(Corridor, BadFilesFailWithTheLine) {
  std::istringstream bad("mm,latitude,longitude\n53.0,36.1,-86.7\n53.01,abc,-86.7\n");
  try {
    MileMarkerLine::from_csv(bad);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  std::istringstream dir("vsl_id,direction,mile_marker,latitude,longitude\n1,n,53.1,36.1,-86.7\n");
  EXPECT_THROW(GantryMap::from_csv(dir), std::runtime_error);
  std::istringstream dup("vsl_id,direction,mile_marker,latitude,longitude\n1,e,53.1,36.1,-86.7\n1,w,53.2,36.1,-86.7\n");
  EXPECT_THROW(GantryMap::from_csv(dup), std::runtime_error);
  EXPECT_THROW(MileMarkerLine::from_csv_file("/nonexistent/mm.csv"), std::runtime_error);
}
