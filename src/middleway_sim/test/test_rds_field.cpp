#include <gtest/gtest.h>

#include <cmath>

#include "middleway_sim/core/rds_speed_field.h"
#include "middleway_sim/core/units.h"

using middleway_sim::mph_to_mps;
using middleway_sim::RdsSpeedField;

namespace {
const std::string kHeader =
    "tdot_milemarker,time_unix_fix,lane1_speed,lane1_volume,lane1_occ,lane2_speed,lane2_volume,"
    "lane2_occ,lane3_speed,lane3_volume,lane3_occ,lane4_speed,lane4_volume,lane4_occ,milemarker\n";

std::string row(double mm, double t, double l1, double l2, double l3, double l4) {
  auto f = [](double v) { return std::isnan(v) ? std::string() : std::to_string(v); };
  return std::to_string(mm) + "," + std::to_string(t) + "," + f(l1) + ",1,1," + f(l2) + ",1,1," +
         f(l3) + ",1,1," + f(l4) + ",1,1," + std::to_string(mm) + "\n";
}
const double N = std::nan("");
const std::string kExcerpt = std::string(MW_SIM_TEST_DATA) + "/rds_2024-07-08_0700_mm57-63.csv";
}  // namespace

TEST(RdsSpeedField, RealExcerptLoadsWithItsStationsAndSamples) {
  const auto f = RdsSpeedField::load(kExcerpt);
  EXPECT_EQ(f.station_mm().size(), 16u);
  EXPECT_EQ(f.samples(), 40u);
  EXPECT_DOUBLE_EQ(f.sample_period_s(), 30.0);
  EXPECT_DOUBLE_EQ(f.start_unix_s(), 1720440030.0);
  EXPECT_DOUBLE_EQ(f.min_mm(), 57.36);
  // First row of the excerpt: 57.36 at 07:00:30, lanes 47/45/40/35 mph.
  EXPECT_NEAR(f.cell_mps(0, 0, 1), mph_to_mps(47.0), 1e-4);
  EXPECT_NEAR(f.cell_mps(0, 0, 4), mph_to_mps(35.0), 1e-4);
  EXPECT_NEAR(f.speed_mps(57.36, 0.0, 2), mph_to_mps(45.0), 1e-4);
  EXPECT_NEAR(f.speed_mps(57.36, 30.0, 2), mph_to_mps(30.0), 1e-4);
  // The morning is congested there: stop-and-go speeds well below 20 mph occur.
  double lowest = 1e9;
  for (size_t s = 0; s < f.station_mm().size(); ++s)
    for (size_t k = 0; k < f.samples(); ++k) lowest = std::min(lowest, f.cell_mps(s, k, 2));
  EXPECT_LT(lowest, mph_to_mps(20.0));
}

TEST(RdsSpeedField, InterpolatesBilinearlyAndHoldsAtTheEdges) {
  const std::string csv = kHeader + row(60, 1000, 60, 60, 60, 60) + row(60, 1030, 40, 40, 40, 40) +
                          row(61, 1000, 20, 20, 20, 20) + row(61, 1030, 0.5, 0.5, 0.5, 0.5);
  const auto f = RdsSpeedField::parse(csv, "synthetic");
  EXPECT_NEAR(f.speed_mps(60.5, 15.0, 1), mph_to_mps((60 + 40 + 20 + 0.5) / 4), 1e-4);
  EXPECT_NEAR(f.speed_mps(60.0, 15.0, 3), mph_to_mps(50.0), 1e-4);
  EXPECT_NEAR(f.speed_mps(59.0, -100.0, 1), mph_to_mps(60.0), 1e-4);  // held at the edges
  EXPECT_NEAR(f.speed_mps(70.0, 5000.0, 1), mph_to_mps(0.5), 1e-4);
  EXPECT_NEAR(f.mean_speed_mps(60.0, 0.0), mph_to_mps(60.0), 1e-4);
  EXPECT_THROW(f.speed_mps(60.0, 0.0, 5), std::out_of_range);
}

TEST(RdsSpeedField, MissingLanesTakeTheStationsOtherLanes) {
  // Lane 2 empty, lane 3 a negative sentinel, lane 4 above 100 mph: all missing (rule 1-2).
  const std::string csv = kHeader + row(60, 0, 50, N, -63, 140) + row(60, 30, 50, 50, 50, 50) +
                          row(61, 0, 50, 50, 50, 50) + row(61, 30, 50, 50, 50, 50);
  const auto f = RdsSpeedField::parse(csv, "synthetic");
  EXPECT_NEAR(f.cell_mps(0, 0, 2), mph_to_mps(50.0), 1e-4);
  EXPECT_NEAR(f.cell_mps(0, 0, 3), mph_to_mps(50.0), 1e-4);
  EXPECT_NEAR(f.cell_mps(0, 0, 4), mph_to_mps(50.0), 1e-4);
  EXPECT_EQ(f.cells_missing(), 3u);
}

TEST(RdsSpeedField, EmptyStationTimesAreInterpolatedInTime) {
  const std::string csv = kHeader + row(60, 0, 60, 60, 60, 60) + row(60, 30, N, N, N, N) +
                          row(60, 60, 30, 30, 30, 30) + row(61, 0, 50, 50, 50, 50) +
                          row(61, 60, 50, 50, 50, 50) +  // no row at t=30 for station 61
                          row(62, 0, N, N, N, N) + row(62, 30, N, N, N, N) + row(62, 60, N, N, N, N);
  const auto f = RdsSpeedField::parse(csv, "synthetic");
  EXPECT_EQ(f.station_mm().size(), 2u);  // station 62 had no valid sample (rule 4)
  EXPECT_EQ(f.stations_dropped(), 1u);
  EXPECT_NEAR(f.cell_mps(0, 1, 1), mph_to_mps(45.0), 1e-4);
  EXPECT_NEAR(f.cell_mps(1, 1, 3), mph_to_mps(50.0), 1e-4);
}

TEST(RdsSpeedField, BadFilesGiveErrorsThatNameTheProblem) {
  auto message = [](const std::string& csv) {
    try {
      RdsSpeedField::parse(csv, "bad.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("milemarker,time_unix_fix\n1,2\n").find("no column 'lane1_speed'"), std::string::npos);
  EXPECT_NE(message(kHeader + row(60, 0, 1, 1, 1, 1) + row(60, 0, 1, 1, 1, 1)).find("bad.csv:3: duplicate"),
            std::string::npos);
  EXPECT_NE(message(kHeader + row(60, 0, 1, 1, 1, 1) + row(60, 30, 1, 1, 1, 1)).find("fewer than 2 stations"),
            std::string::npos);
  EXPECT_NE(message(kHeader + row(60, 0, 1, 1, 1, 1)).find("fewer than 2 time samples"), std::string::npos);
  EXPECT_NE(message(kHeader + "60,abc,1,1,1,1,1,1,1,1,1,1,1,1,60\n").find("bad.csv:2: column 'time_unix_fix'"),
            std::string::npos);
  EXPECT_NE(message(kHeader + "60,0,1\n").find("bad.csv:2: 3 fields"), std::string::npos);
  EXPECT_THROW(RdsSpeedField::load("/nonexistent.csv"), std::runtime_error);
}
