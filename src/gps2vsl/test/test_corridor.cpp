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

TEST(Corridor, TableRowsAreExposedSorted) {
  std::istringstream in("mm,latitude,longitude\n53.02,36.3,-86.5\n53.0,36.1,-86.7\n53.01, 36.2 ,-86.6\n");
  const auto line = MileMarkerLine::from_csv(in);
  ASSERT_EQ(line.mile_markers(), (std::vector<double>{53.0, 53.01, 53.02}));
  ASSERT_EQ(line.points().size(), 3u);
  EXPECT_DOUBLE_EQ(line.points()[1].lat_deg, 36.2);
  EXPECT_DOUBLE_EQ(line.points()[2].lon_deg, -86.5);
  EXPECT_TRUE(line.contains(53.0));
  EXPECT_TRUE(line.contains(53.015));
  EXPECT_FALSE(line.contains(52.999));
  EXPECT_FALSE(line.contains(53.021));
}

TEST(Corridor, CourseIsTheGeodesicAzimuthInTheDirectionOfTravel) {
  const auto line = real_line();
  auto azimuth = [](const LatLon& a, const LatLon& b) {
    double s, azi1, azi2;
    GeographicLib::Geodesic::WGS84().Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, s, azi1, azi2);
    return azi1 < 0 ? azi1 + 360.0 : azi1;
  };
  // MM 61 -> 58 runs north-west towards Nashville: westbound heads NW, eastbound SE.
  const double west = line.course_deg(60.0, Direction::West);
  EXPECT_GT(west, 270.0);
  EXPECT_LT(west, 360.0);
  EXPECT_NEAR(west, azimuth(line.position(60.005), line.position(59.995)), 1e-6);
  const double east = line.course_deg(60.0, Direction::East);
  EXPECT_NEAR(east, azimuth(line.position(59.995), line.position(60.005)), 1e-6);
  EXPECT_NEAR(std::fmod(west - east + 360.0, 360.0), 180.0, 0.01);
  // It agrees with the road bearing of the projection (a planar bearing) to a small angle.
  EXPECT_NEAR(east, line.project(line.position(60.0)).road_bearing_rad * 180.0 / kPi, 0.5);
  // At the line's ends the 0.01 mile lies inside the line; beyond them the course is the end's.
  const double first = line.first_mile_marker();
  EXPECT_NEAR(line.course_deg(first, Direction::West), azimuth(line.position(first + 0.01), line.position(first)), 1e-6);
  EXPECT_DOUBLE_EQ(line.course_deg(first - 1.0, Direction::West), line.course_deg(first, Direction::West));
  const double last = line.last_mile_marker();
  EXPECT_NEAR(line.course_deg(last, Direction::East), azimuth(line.position(last - 0.01), line.position(last)), 1e-6);
}

TEST(Corridor, ParsersRejectOutOfRangePositionsAndAcceptEitherCase) {
  std::istringstream far("mm,latitude,longitude\n53.0,36.1,-86.7\n53.01,136.1,-86.7\n");
  try {
    MileMarkerLine::from_csv(far);
    FAIL() << "accepted latitude 136.1";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  std::istringstream far_gantry("vsl_id,direction,mile_marker,latitude,longitude\n1,e,53.1,36.1,-186.7\n");
  EXPECT_THROW(GantryMap::from_csv(far_gantry), std::runtime_error);
  std::istringstream upper("vsl_id,direction,mile_marker,latitude,longitude\n1,E,53.1,36.1,-86.7\n 2 , W ,53.2,36.1,-86.7\n\n");
  const auto map = GantryMap::from_csv(upper);
  ASSERT_EQ(map.all().size(), 2u);
  EXPECT_EQ(map.find(1)->direction, Direction::East);
  EXPECT_EQ(map.find(2)->direction, Direction::West);
}

TEST(Corridor, PositionReturnsTableRowsAndInterpolatesLinearlyBetweenThem) {
  const auto line = real_line();
  const auto p = line.position(60.98);  // a row of the table
  EXPECT_NEAR(p.lat_deg, 36.030337778, 1e-9);
  EXPECT_NEAR(p.lon_deg, -86.638303231, 1e-9);
  const auto a = line.position(60.98), b = line.position(60.99), m = line.position(60.985);
  EXPECT_NEAR(m.lat_deg, 0.5 * (a.lat_deg + b.lat_deg), 1e-12);
  EXPECT_NEAR(m.lon_deg, 0.5 * (a.lon_deg + b.lon_deg), 1e-12);
  // Clamped beyond the ends.
  EXPECT_DOUBLE_EQ(line.position(40.0).lat_deg, line.position(line.first_mile_marker()).lat_deg);
  EXPECT_DOUBLE_EQ(line.position(99.0).lon_deg, line.position(line.last_mile_marker()).lon_deg);
}
