#include "gps2vsl/core/gps_input.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace gps2vsl;

TEST(GpsValidator, RejectsAndCountsEachKind) {
  GpsValidator v;
  EXPECT_EQ(v.check({0.0, {36.0, -86.6}, 0}), FixVerdict::Accepted);
  EXPECT_EQ(v.check({1.0, {36.0, -86.6}, kStatusNoFix}), FixVerdict::NoFix);
  EXPECT_EQ(v.check({1.0, {std::nan(""), -86.6}, 0}), FixVerdict::NotFinite);
  EXPECT_EQ(v.check({1.0, {36.0, INFINITY}, 0}), FixVerdict::NotFinite);
  EXPECT_EQ(v.check({std::nan(""), {36.0, -86.6}, 0}), FixVerdict::NotFinite);
  EXPECT_EQ(v.check({1.0, {91.0, -86.6}, 0}), FixVerdict::OutOfRange);
  EXPECT_EQ(v.check({1.0, {36.0003, -86.6}, 1}), FixVerdict::Accepted);  // SBAS fix, 33 m on
  EXPECT_EQ(v.check({2.0, {36.1, -86.6}, 0}), FixVerdict::Jump);        // 11 km in 1 s
  const auto& c = v.counters();
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.no_fix, 1u);
  EXPECT_EQ(c.not_finite, 3u);
  EXPECT_EQ(c.out_of_range, 1u);
  EXPECT_EQ(c.jump, 1u);
  EXPECT_EQ(c.rejected(), 6u);
}

TEST(GpsValidator, LongOutageAllowsAMatchingDistance) {
  GpsValidator v;
  ASSERT_EQ(v.check({0.0, {36.0, -86.6}, 0}), FixVerdict::Accepted);
  // 2.2 km after 60 s of no fix: 37 m/s, plausible.
  EXPECT_EQ(v.check({60.0, {36.02, -86.6}, 0}), FixVerdict::Accepted);
}

TEST(GpsValidator, ConsistentFixesAtTheNewPlaceReanchor) {
  GpsValidator v({70.0, 500.0, 3});
  ASSERT_EQ(v.check({0.0, {36.0, -86.6}, 0}), FixVerdict::Accepted);
  EXPECT_EQ(v.check({1.0, {36.2, -86.6}, 0}), FixVerdict::Jump);
  EXPECT_EQ(v.check({2.0, {36.2002, -86.6}, 0}), FixVerdict::Jump);
  EXPECT_EQ(v.check({3.0, {36.2004, -86.6}, 0}), FixVerdict::Reanchored);
  EXPECT_EQ(v.check({4.0, {36.2006, -86.6}, 0}), FixVerdict::Accepted);
  // Alternating glitches never confirm each other.
  EXPECT_EQ(v.check({5.0, {35.5, -86.6}, 0}), FixVerdict::Jump);
  EXPECT_EQ(v.check({6.0, {36.9, -86.6}, 0}), FixVerdict::Jump);
  EXPECT_EQ(v.check({7.0, {35.5, -86.6}, 0}), FixVerdict::Jump);
  EXPECT_EQ(v.check({8.0, {36.2010, -86.6}, 0}), FixVerdict::Accepted);
}

TEST(GpsValidator, StampGoingBackwardsReanchors) {
  GpsValidator v;
  ASSERT_EQ(v.check({100.0, {36.0, -86.6}, 0}), FixVerdict::Accepted);
  EXPECT_EQ(v.check({5.0, {35.9, -86.5}, 0}), FixVerdict::Reanchored);  // a bag looping
}

TEST(GpsCsv, ReadsLibpandaLog) {
  std::istringstream in(
      "Gpstime,Status,Long,Lat,Alt,HDOP,PDOP,VDOP,Systime\r\n"
      "1720440000.100000,A,-86.6051100,36.0123400,180.2,0.80,1.50,1.20,1720440000.120000\r\n"
      "1720440000.200000,V,0.0000000,0.0000000,0.0,99.99,99.99,99.99,1720440000.220000\r\n"
      "garbage line\r\n"
      "1720440000.300000,X,-86.6,36.0,0,0,0,0,0\r\n"
      "1720440000.400000,A,-86.6051900,36.0122800,180.1,0.80,1.50,1.20,1720440000.420000\r\n");
  const auto log = read_gps_csv(in);
  ASSERT_EQ(log.fixes.size(), 3u);
  EXPECT_DOUBLE_EQ(log.fixes[0].t_s, 1720440000.1);
  EXPECT_DOUBLE_EQ(log.fixes[0].position.lat_deg, 36.01234);
  EXPECT_DOUBLE_EQ(log.fixes[0].position.lon_deg, -86.60511);
  EXPECT_EQ(log.fixes[0].status, 0);
  EXPECT_EQ(log.fixes[1].status, kStatusNoFix);
  EXPECT_EQ(log.bad_lines, 2u);
  ASSERT_EQ(log.errors.size(), 2u);
  EXPECT_EQ(log.errors[0].rfind("line 4", 0), 0u) << log.errors[0];
  GpsValidator v;
  for (const auto& f : log.fixes) v.check(f);
  EXPECT_EQ(v.counters().accepted, 2u);
  EXPECT_EQ(v.counters().no_fix, 1u);
}

TEST(GpsCsv, ColumnsByNameAndMissingHeader) {
  std::istringstream reordered("Lat,Long,Status,Gpstime\n36.0,-86.6,A,12.5\n");
  const auto log = read_gps_csv(reordered);
  ASSERT_EQ(log.fixes.size(), 1u);
  EXPECT_DOUBLE_EQ(log.fixes[0].t_s, 12.5);
  EXPECT_DOUBLE_EQ(log.fixes[0].position.lat_deg, 36.0);
  std::istringstream nohdr("1,A,-86.6,36.0\n");
  EXPECT_THROW(read_gps_csv(nohdr), std::runtime_error);
  std::istringstream empty("");
  EXPECT_THROW(read_gps_csv(empty), std::runtime_error);
}
