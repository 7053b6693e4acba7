// Hostile inputs to the simulator's readers and the schedule derivation: each is refused with
// a message naming the file, line and column (or the argument), never accepted or spun on.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "middleway_sim/core/csv.h"
#include "middleway_sim/core/leader_profile.h"
#include "middleway_sim/core/rds_speed_field.h"
#include "middleway_sim/core/vsl_schedule.h"

using namespace middleway_sim;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

const char* kRdsHeader = "milemarker,time_unix_fix,lane1_speed,lane2_speed,lane3_speed,lane4_speed\n";

RdsSpeedField small_field() {
  std::ostringstream csv;
  csv << kRdsHeader;
  for (double mm : {60.0, 61.0})
    for (int k = 0; k < 5; ++k) csv << mm << "," << 1000 + 30 * k << ",60,60,60,60\n";
  return RdsSpeedField::parse(csv.str(), "rds");
}

}  // namespace

TEST(Readers, InfiniteRequiredNumbersAreRefusedWithTheirLine) {
  const std::string e = error_of([] { LeaderProfile::parse("time_s,speed_mps\n0,10\ninf,10\n", "leader.csv"); });
  EXPECT_NE(e.find("leader.csv:3: column 'time_s': not a finite number: 'inf'"), std::string::npos) << e;
  const std::string e2 = error_of([] { LeaderProfile::parse("time_s,speed_mps\n0,10\n1,-nan\n", "leader.csv"); });
  EXPECT_NE(e2.find("leader.csv:3: column 'speed_mps': empty"), std::string::npos) << e2;
}

TEST(Readers, ScheduleIdsAndLimitsMustBeWholeNumbersInRange) {
  // 1e20 would overflow the int it is stored in (undefined behaviour before).
  for (const char* row : {"0,1e20,70", "0,41.5,70", "0,-1,70", "0,41,70.5", "0,41,101", "nan,41,70"}) {
    const std::string e = error_of([&] { parse_vsl_schedule_csv(std::string("time_s,gantry_id,mph\n") + row + "\n", "s.csv"); });
    EXPECT_NE(e.find("s.csv:2: column '"), std::string::npos) << row << ": " << e;
  }
  const auto s = parse_vsl_schedule_csv("time_s,gantry_id,mph\n0,41,70\n30,41,55\n", "s.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].gantry_id, 41);
  EXPECT_EQ(s[1].mph, 55);
}

TEST(Readers, RdsFieldKeepsItsCleaningRuleForInfiniteLaneSpeeds) {
  // "> 100 mph is missing": an infinite lane speed takes the station's other lanes (60 mph).
  std::ostringstream csv;
  csv << kRdsHeader;
  for (double mm : {60.0, 61.0})
    for (int k = 0; k < 3; ++k) csv << mm << "," << 1000 + 30 * k << ",inf,60,60,60\n";
  const RdsSpeedField f = RdsSpeedField::parse(csv.str(), "rds");
  EXPECT_NEAR(f.speed_mps(60.5, 30.0, 1), 60 * 0.44704, 1e-4);
  EXPECT_EQ(f.cells_missing(), 6u);  // one lane in each of the 6 rows
}

TEST(Readers, RdsFieldMemoryIsBoundedByTheFileNotByItsStamps) {
  // 300 rows on a diagonal (each station at its own time) would make a 300 x 300 grid.
  std::ostringstream csv;
  csv << kRdsHeader;
  for (int i = 0; i < 300; ++i) csv << 55 + 0.01 * i << "," << 1000 + 30 * i << ",60,60,60,60\n";
  const std::string e = error_of([&] { RdsSpeedField::parse(csv.str(), "rds"); });
  EXPECT_NE(e.find("300 stations x 300 times for 300 rows"), std::string::npos) << e;
}

TEST(Readers, DeriveScheduleRefusesAnEndlessSpan) {
  const RdsSpeedField f = small_field();
  const std::vector<Gantry> g = {{41, 60.5}};
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  for (double d : {inf, nan, -1.0, 3 * 86400.0})
    EXPECT_THROW(derive_vsl_schedule(f, g, VslRule{}, 0.0, d), std::invalid_argument) << d;
  EXPECT_THROW(derive_vsl_schedule(f, g, VslRule{}, nan, 60.0), std::invalid_argument);
  // 120 s at a 30 s period: t = 0, 30, 60, 90, 120 are evaluated, one row (the first posting).
  EXPECT_FALSE(derive_vsl_schedule(f, g, VslRule{}, 0.0, 120.0).empty());
}
