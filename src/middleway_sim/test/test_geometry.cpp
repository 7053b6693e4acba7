#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <fstream>

#include "middleway_sim/mile_marker_line.h"
#include "middleway_sim/units.h"

using middleway_sim::MileMarkerLine;

namespace {
const std::string kTable = std::string(MW_SIM_TEST_DATA) + "/mm_locations_58_62.csv";

double distance_m(const middleway_sim::GeoPoint& a, const middleway_sim::GeoPoint& b) {
  double s = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latitude_deg, a.longitude_deg, b.latitude_deg,
                                           b.longitude_deg, s);
  return s;
}
}  // namespace

TEST(MileMarkerLine, TablePointsAreReturnedExactly) {
  const auto line = MileMarkerLine::load(kTable);
  EXPECT_DOUBLE_EQ(line.min_mm(), 58.0);
  EXPECT_DOUBLE_EQ(line.max_mm(), 62.0);
  // Rows of the gps2vsl table.
  const auto p = line.position(60.98);
  EXPECT_NEAR(p.latitude_deg, 36.0303377781272, 1e-12);
  EXPECT_NEAR(p.longitude_deg, -86.6383032313735, 1e-12);
  const auto q = line.position(58.0);
  EXPECT_NEAR(q.latitude_deg, 36.058421, 1e-12);
  EXPECT_NEAR(q.longitude_deg, -86.6781, 1e-12);
}

TEST(MileMarkerLine, InterpolatesBetweenPoints) {
  const auto line = MileMarkerLine::load(kTable);
  const auto a = line.position(60.98), b = line.position(60.99), m = line.position(60.985);
  EXPECT_NEAR(m.latitude_deg, 0.5 * (a.latitude_deg + b.latitude_deg), 1e-12);
  EXPECT_NEAR(m.longitude_deg, 0.5 * (a.longitude_deg + b.longitude_deg), 1e-12);
  EXPECT_THROW(line.position(57.99), std::out_of_range);
  EXPECT_THROW(line.position(62.01), std::out_of_range);
}

TEST(MileMarkerLine, OneMileAlongTheTableIsAboutAMileOnTheGround) {
  const auto line = MileMarkerLine::load(kTable);
  double along = 0;
  for (double mm = 59.0; mm < 60.0 - 1e-9; mm += 0.01) along += distance_m(line.position(mm), line.position(mm + 0.01));
  EXPECT_NEAR(along, middleway_sim::kMetersPerMile, 0.03 * middleway_sim::kMetersPerMile);
}

TEST(MileMarkerLine, WestboundCourseIsTheBearingTowardsLowerMileMarkers) {
  const auto line = MileMarkerLine::load(kTable);
  // MM 61 -> 58 runs north-west towards Nashville.
  const double course = line.westbound_course_deg(60.0);
  EXPECT_GT(course, 270.0);
  EXPECT_LT(course, 360.0);
  double s, azi1, azi2;
  const auto a = line.position(60.005), b = line.position(59.995);
  GeographicLib::Geodesic::WGS84().Inverse(a.latitude_deg, a.longitude_deg, b.latitude_deg,
                                           b.longitude_deg, s, azi1, azi2);
  EXPECT_NEAR(course, azi1 < 0 ? azi1 + 360 : azi1, 1e-6);
}

TEST(MileMarkerLine, BadTablesGiveClearErrors) {
  EXPECT_THROW(MileMarkerLine::load("/nonexistent/mm.csv"), std::runtime_error);
  const std::string path = ::testing::TempDir() + "/mm_bad.csv";
  { std::ofstream(path) << "mm,lat,longitude\n1,2,3\n"; }
  try {
    MileMarkerLine::load(path);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'latitude'"), std::string::npos) << e.what();
  }
  { std::ofstream(path) << "mm,latitude,longitude\n1,36,-86\n1,36.1,-86\n"; }
  EXPECT_THROW(MileMarkerLine::load(path), std::runtime_error);
  { std::ofstream(path) << "mm,latitude,longitude\n1,36,-86\n2,x,-86\n"; }
  try {
    MileMarkerLine::load(path);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
}
