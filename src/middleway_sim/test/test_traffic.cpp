#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "middleway_sim/core/leader_profile.h"
#include "middleway_sim/core/rds_speed_field.h"
#include "middleway_sim/core/traffic.h"

using namespace middleway_sim;

namespace {
const std::string kExcerpt = std::string(MW_SIM_TEST_DATA) + "/rds_2024-07-08_0700_mm57-63.csv";

// The smallest bumper-to-bumper gap between consecutive vehicles of any lane.
double min_gap(const std::vector<Vehicle>& vs) {
  double g = 1e9;
  for (const auto& a : vs)
    for (const auto& b : vs)
      if (&a != &b && a.lane == b.lane && b.position_m >= a.position_m)
        g = std::min(g, b.position_m - b.length_m - a.position_m);
  return g;
}
}  // namespace

TEST(CarFollowing, FreeRoadTracksTheDesiredSpeedAndGapsForceBraking) {
  CarFollowingParams p;
  EXPECT_NEAR(follow_accel_mps2(p, 25.0, 25.0, INFINITY, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(follow_accel_mps2(p, 0.0, 25.0, INFINITY, 0.0), p.accel_max_mps2, 1e-9);
  // Far above the desired speed it slows at the comfortable rate, not as an emergency.
  EXPECT_NEAR(follow_accel_mps2(p, 30.0, 5.0, INFINITY, 0.0), -p.decel_comfort_mps2, 1e-9);
  // A platoon at the equilibrium gap (standstill gap + speed x headway) keeps its speed.
  EXPECT_NEAR(follow_accel_mps2(p, 20.0, 30.0, p.min_gap_m + 20.0 * p.time_headway_s, 20.0), 0.0, 1e-9);
  // Closing on a stopped car: at least the kinematic deceleration v^2 / 2 (gap - s0).
  EXPECT_LE(follow_accel_mps2(p, 20.0, 30.0, 52.5, 0.0), -4.0);
  EXPECT_LE(follow_accel_mps2(p, 10.0, 30.0, 200.0, 0.0), 0.0);
  EXPECT_NEAR(follow_accel_mps2(p, 30.0, 30.0, 20.0, 0.0), -p.decel_max_mps2, 1e-9);
}

TEST(Traffic, StopAndGoFieldNeverMakesVehiclesCollide) {
  // A wave: 30 m/s, then 2 m/s, repeating every 120 s, moving upstream.
  SpeedField wave = [](double mm, double t, int) {
    return std::sin(2 * M_PI * (t / 120.0 + mm * 2.0)) > 0 ? 30.0 : 2.0;
  };
  TrafficParams p;
  Traffic traffic(p, wave, 70.0, {1, 2, 3});
  double ego = 0.0, ego_v = 20.0;
  traffic.initialize(0.0, ego, ego_v, 2, nullptr);
  double lowest = 1e9;
  for (int i = 0; i < 6000; ++i) {  // 600 s at 0.1 s
    const double t = i * 0.1;
    const Vehicle* lead = traffic.leader_of(ego, 2);
    // An ego that follows its leader too (IDM) so the window moves along.
    const double a = follow_accel_mps2(p.follow, ego_v, 30.0, lead ? lead->position_m - lead->length_m - ego : INFINITY,
                                    lead ? lead->speed_mps : 0.0);
    ego_v = std::max(0.0, ego_v + a * 0.1);
    ego += ego_v * 0.1;
    traffic.step(t, 0.1, ego, ego_v, 2);
    lowest = std::min(lowest, min_gap(traffic.vehicles()));
    for (const auto& v : traffic.vehicles()) ASSERT_GE(v.speed_mps, 0.0);
  }
  EXPECT_GT(lowest, 0.0);
  EXPECT_GT(ego, 1000.0);  // moved along with the traffic
}

TEST(Traffic, WindowHoldsALeaderAndAdjacentVehiclesAheadAndBehind) {
  Traffic traffic(TrafficParams{}, [](double, double, int) { return 25.0; }, 70.0, {1, 2, 3});
  traffic.initialize(0.0, 0.0, 25.0, 2, nullptr);
  for (int i = 0; i < 600; ++i) traffic.step(i * 0.1, 0.1, 25.0 * (i + 1) * 0.1, 25.0, 2);
  const double ego = 25.0 * 60.0;
  const Vehicle* lead = traffic.leader_of(ego, 2);
  ASSERT_NE(lead, nullptr);
  EXPECT_GT(lead->position_m - lead->length_m - ego, 5.0);
  std::map<int, int> ahead, behind;
  for (const auto& v : traffic.vehicles()) {
    (v.position_m > ego ? ahead : behind)[v.lane]++;
    EXPECT_NEAR(v.speed_mps, 25.0, 1.0);  // everyone at the field speed
  }
  EXPECT_GE(ahead[1], 3);
  EXPECT_GE(ahead[3], 3);
  EXPECT_GE(behind[1], 1);
  EXPECT_EQ(behind[2], 0);  // nobody tailgates the ego in its own lane
}

TEST(Traffic, VehiclesFollowTheRealRdsField) {
  const auto field = RdsSpeedField::load(kExcerpt);
  // Start at MM 62.5 (the excerpt spans 57.36-62.63), westbound.
  SpeedField f = [&](double mm, double t, int lane) { return field.speed_mps(mm, t, lane); };
  Traffic traffic(TrafficParams{}, f, 62.5, {1, 2, 3});
  traffic.initialize(0.0, 0.0, 15.0, 2, nullptr);
  double ego = 0.0;
  for (int i = 0; i < 1200; ++i) {
    const Vehicle* lead = traffic.leader_of(ego, 2);
    const double v = lead ? std::min(lead->speed_mps, (lead->position_m - lead->length_m - ego - 10.0) / 1.5) : 10.0;
    ego += std::max(0.0, v) * 0.1;
    traffic.step(i * 0.1, 0.1, ego, std::max(0.0, v), 2);
  }
  // Vehicles with room ahead drive at the field's speed at their own position and time.
  int free = 0;
  double err = 0;
  for (const auto& v : traffic.vehicles()) {
    const Vehicle* ahead = nullptr;
    for (const auto& o : traffic.vehicles())
      if (o.lane == v.lane && o.position_m > v.position_m && (!ahead || o.position_m < ahead->position_m)) ahead = &o;
    if (ahead && ahead->position_m - ahead->length_m - v.position_m < 80.0) continue;
    ++free;
    err += std::abs(v.speed_mps - field.speed_mps(traffic.mile_marker(v.position_m), 120.0, v.lane));
  }
  ASSERT_GT(free, 0);
  EXPECT_LT(err / free, 2.0);
}

TEST(Traffic, ScriptedLeaderFollowsItsProfileAndItsLaneColumnMakesACutIn) {
  const auto leader = LeaderProfile::parse(
      "time_s,speed_mps,lane\n0,20,3\n10,20,3\n10.1,20,2\n20,10,2\n", "cutin.csv");
  TrafficParams params;
  params.scripted_leader_gap_m = 25.0;
  params.initial_leader_gap_m = 60.0;
  Traffic traffic(params, [](double, double, int) { return 20.0; }, 70.0, {1, 2, 3});
  traffic.initialize(0.0, 0.0, 20.0, 2, &leader);
  int scripted_id = -1;
  for (const auto& v : traffic.vehicles()) if (v.scripted) scripted_id = v.id;
  ASSERT_GE(scripted_id, 0);
  double ego = 0.0;
  for (int i = 0; i < 150; ++i) {
    const double t = i * 0.1;
    ego += 20.0 * 0.1;
    traffic.step(t, 0.1, ego, 20.0, 2);
    const Vehicle* lead = traffic.leader_of(ego, 2);
    ASSERT_NE(lead, nullptr);
    if (t < 9.9) EXPECT_NE(lead->id, scripted_id) << t;
    if (t > 10.5) {
      EXPECT_EQ(lead->id, scripted_id) << t;
      EXPECT_NEAR(lead->speed_mps, leader.speed_mps(t + 0.1), 1e-9);
    }
  }
}

TEST(Traffic, LeaderProfileTimeStartsWithTheDrive) {
  // A drive that starts 3600 s into the field: the profile still starts at its own t=0.
  const auto leader = LeaderProfile::parse("time_s,speed_mps\n0,20\n10,20\n12,10\n100,10\n", "l.csv");
  Traffic traffic(TrafficParams{}, [](double, double, int) { return 20.0; }, 70.0, {2});
  traffic.initialize(3600.0, 0.0, 20.0, 2, &leader);
  double ego = 0.0;
  for (int i = 0; i < 100; ++i) traffic.step(3600.0 + i * 0.1, 0.1, ego += 2.0, 20.0, 2);
  ASSERT_NE(traffic.leader_of(ego, 2), nullptr);
  EXPECT_NEAR(traffic.leader_of(ego, 2)->speed_mps, 20.0, 1e-9);
  for (int i = 100; i < 150; ++i) traffic.step(3600.0 + i * 0.1, 0.1, ego += 1.0, 10.0, 2);
  EXPECT_NEAR(traffic.leader_of(ego, 2)->speed_mps, 10.0, 1e-9);
}

TEST(Traffic, AdjacentDriversFillALargeGapAheadOfTheEgo) {
  // The ego holds 20 m/s while the field runs at 30: without gap filling its leader pulls away.
  auto run = [](bool filling) {
    TrafficParams p;
    p.gap_filling = filling;
    Traffic traffic(p, [](double, double, int) { return 30.0; }, 70.0, {1, 2, 3});
    traffic.initialize(0.0, 0.0, 20.0, 2, nullptr);
    double ego = 0.0, max_gap = 0.0, min_gap = 1e9;
    for (int i = 0; i < 3000; ++i) {
      ego += 2.0;
      traffic.step(i * 0.1, 0.1, ego, 20.0, 2);
      const Vehicle* lead = traffic.leader_of(ego, 2);
      const double g = lead ? lead->position_m - lead->length_m - ego : 1e9;
      if (i > 600) max_gap = std::max(max_gap, std::min(g, 1e9));
      min_gap = std::min(min_gap, g);
    }
    return std::make_tuple(traffic.gap_fills(), max_gap, min_gap);
  };
  const auto [fills, max_gap, min_gap] = run(true);
  EXPECT_GT(fills, 5);
  EXPECT_LT(max_gap, 200.0);
  EXPECT_GT(min_gap, 2.5 + 1.2 * 20.0 - 1.0);  // nobody lands closer than the landing headway
  const auto [no_fills, free_gap, unused] = run(false);
  (void)unused;
  EXPECT_EQ(no_fills, 0);
  EXPECT_GT(free_gap, 250.0);
}

TEST(Traffic, CutInMovesTheNearestAdjacentVehicleIntoTheEgoLane) {
  Traffic traffic(TrafficParams{}, [](double, double, int) { return 25.0; }, 70.0, {1, 2, 3});
  traffic.initialize(0.0, 0.0, 25.0, 2, nullptr);
  const int id = traffic.cut_in(0.0, 0.0, 2, 15.0);
  ASSERT_GE(id, 0);
  const Vehicle* lead = traffic.leader_of(0.0, 2);
  ASSERT_NE(lead, nullptr);
  EXPECT_EQ(lead->id, id);
  EXPECT_LT(lead->position_m - lead->length_m, 40.0);
}

TEST(LeaderProfile, InterpolatesAndRejectsBadFiles) {
  const auto p = LeaderProfile::parse("time_s,speed_mps\n0,20\n10,10\n", "l.csv");
  EXPECT_DOUBLE_EQ(p.speed_mps(5.0), 15.0);
  EXPECT_DOUBLE_EQ(p.speed_mps(-1.0), 20.0);
  EXPECT_DOUBLE_EQ(p.speed_mps(100.0), 10.0);
  EXPECT_EQ(p.lane(3.0), 0);
  EXPECT_FALSE(p.has_lane());
  auto message = [](const std::string& csv) {
    try { LeaderProfile::parse(csv, "l.csv"); } catch (const std::runtime_error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_NE(message("time_s,speed_mps\n0,20\n0,10\n").find("l.csv:3: time_s must increase"), std::string::npos);
  EXPECT_NE(message("time_s,speed_mps\n0,-1\n1,10\n").find("l.csv:2: speed_mps"), std::string::npos);
  EXPECT_NE(message("time_s,speed_mps,lane\n0,1,5\n1,10,2\n").find("lane must be 1..4"), std::string::npos);
  EXPECT_NE(message("time,speed_mps\n0,1\n1,1\n").find("no column 'time_s'"), std::string::npos);
  EXPECT_NE(message("time_s,speed_mps\n0,1\n").find("at least 2 rows"), std::string::npos);
}
