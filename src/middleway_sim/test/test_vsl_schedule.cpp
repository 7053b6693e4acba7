#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "middleway_sim/core/csv.h"
#include "middleway_sim/core/vsl_schedule.h"

using namespace middleway_sim;

namespace {
const std::string kData = MW_SIM_TEST_DATA;
const std::string kHeader =
    "tdot_milemarker,time_unix_fix,lane1_speed,lane1_volume,lane1_occ,lane2_speed,lane2_volume,"
    "lane2_occ,lane3_speed,lane3_volume,lane3_occ,lane4_speed,lane4_volume,lane4_occ,milemarker\n";

// A synthetic field: speed(mm) in mph, constant in time, 10 minutes at 30 s.
RdsSpeedField field_of(const std::map<double, double>& mph_at_mm) {
  std::ostringstream csv;
  csv << kHeader;
  for (const auto& [mm, mph] : mph_at_mm)
    for (int k = 0; k <= 20; ++k)
      csv << mm << "," << 1000 + 30 * k << "," << mph << ",1,1," << mph << ",1,1," << mph << ",1,1,"
          << mph << ",1,1," << mm << "\n";
  return RdsSpeedField::parse(csv.str(), "synthetic");
}
}  // namespace

TEST(VslSchedule, WestboundGantriesFromTheRealTable) {
  const auto g = load_westbound_gantries(kData + "/vsl_locations.csv");
  EXPECT_EQ(g.size(), 34u);
  for (const auto& x : g) {
    EXPECT_GE(x.mm, 53.0);
    EXPECT_LE(x.mm, 71.0);
  }
}

TEST(VslSchedule, FreeFlowPostsTheRoundedSpeedAndCongestionThirty) {
  const std::vector<Gantry> g = {{1, 60.0}, {2, 61.0}};
  auto free = derive_vsl_schedule(field_of({{59.0, 67.0}, {61.0, 67.0}}), g, VslRule{}, 0, 300);
  ASSERT_EQ(free.size(), 2u);  // one row per gantry, no change
  EXPECT_EQ(free[0].mph, 65);
  EXPECT_EQ(free[1].mph, 65);
  auto jam = derive_vsl_schedule(field_of({{59.0, 8.0}, {61.0, 8.0}}), g, VslRule{}, 0, 300);
  EXPECT_EQ(jam[0].mph, 30);
  auto fast = derive_vsl_schedule(field_of({{59.0, 80.0}, {61.0, 80.0}}), g, VslRule{}, 0, 300);
  EXPECT_EQ(fast[0].mph, 70);
}

TEST(VslSchedule, UpstreamGantriesStepDownTowardsCongestion) {
  // Congestion downstream (low mile markers, westbound) of free flow.
  const std::vector<Gantry> g = {{1, 58.5}, {2, 59.0}, {3, 59.5}, {4, 60.0}, {5, 60.5}};
  const auto s = derive_vsl_schedule(field_of({{57.0, 10.0}, {58.2, 10.0}, {58.3, 70.0}, {61.0, 70.0}}),
                                     g, VslRule{}, 0, 0);
  std::map<int, int> mph;
  for (const auto& c : s) mph[c.gantry_id] = c.mph;
  EXPECT_EQ(mph[1], 30);
  EXPECT_EQ(mph[2], 40);
  EXPECT_EQ(mph[3], 50);
  EXPECT_EQ(mph[4], 60);
  EXPECT_EQ(mph[5], 70);
}

TEST(VslSchedule, RealMorningObeysEveryRule) {
  const auto field = RdsSpeedField::load(kData + "/rds_2024-07-08_0700_mm57-63.csv");
  std::vector<Gantry> g;
  for (const auto& x : load_westbound_gantries(kData + "/vsl_locations.csv"))
    if (x.mm - 0.5 >= 57.0 && x.mm <= 63.0) g.push_back(x);
  ASSERT_GE(g.size(), 8u);
  VslRule rule;
  rule.min_hold_s = 60.0;
  const auto s = derive_vsl_schedule(field, g, rule, 0, field.duration_s());
  std::map<int, double> last_change;
  std::map<int, int> changes;
  for (const auto& c : s) {
    EXPECT_EQ(c.mph % 5, 0);
    EXPECT_GE(c.mph, 30);
    EXPECT_LE(c.mph, 70);
    if (last_change.count(c.gantry_id)) {
      EXPECT_GE(c.t_s - last_change[c.gantry_id], 60.0 - 1e-9);
      ++changes[c.gantry_id];
    }
    last_change[c.gantry_id] = c.t_s;
  }
  int total = 0;
  for (const auto& kv : changes) total += kv.second;
  EXPECT_GT(total, 0);  // a congested morning changes limits
  // Rule 3 at every evaluation time.
  std::sort(g.begin(), g.end(), [](const Gantry& a, const Gantry& b) { return a.mm < b.mm; });
  for (double t = 0; t <= field.duration_s(); t += 30)
    for (size_t i = 1; i < g.size(); ++i)
      EXPECT_LE(posted_mph_at(s, g[i].id, t), posted_mph_at(s, g[i - 1].id, t) + 10 + 1e-9) << t;
}

TEST(VslSchedule, WritesTheFeedServersCsv) {
  const std::vector<VslChange> s = {{0, 21, 70}, {30, 21, 65}, {0, 22, 60}};
  const std::string path = ::testing::TempDir() + "/schedule.csv";
  write_vsl_schedule_csv(path, s, 1000.0, "derived from RDS");
  const auto t = CsvTable::read(path);
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.header(), (std::vector<std::string>{"time_s", "gantry_id", "mph"}));
  EXPECT_DOUBLE_EQ(t.number(1, 0), 1030.0);
  EXPECT_DOUBLE_EQ(t.number(1, 2), 65.0);
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# derived from RDS");
  EXPECT_THROW(write_vsl_schedule_csv("/nonexistent/dir/s.csv", s, 0, ""), std::runtime_error);
}
