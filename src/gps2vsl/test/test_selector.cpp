// Gantry selection on the real corridor: tracks along the real mile-marker line, the real
// gantry table and polygon, through the whole estimator.
#include "gps2vsl/core/vsl_state_estimator.hpp"
#include "test_data.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace gps2vsl;
using namespace gps2vsl::test;

namespace {

VslStateEstimator make() { return VslStateEstimator(real_line(), real_fence(), real_gantries()); }

struct Run {
  std::vector<int> sequence;  // distinct selected gantries, in order
  int fixes_in_corridor = 0;
  bool selection_out_of_range = false;  // a gantry became selected while not within 0.15 mi ahead
};

Run drive(VslStateEstimator& est, const std::vector<GpsFix>& fixes) {
  Run r;
  int last = -1;
  for (const auto& f : fixes) {
    est.on_fix(f);
    const auto s = est.state(f.t_s);
    if (s.in_corridor) ++r.fixes_in_corridor;
    if (s.gantry_id != -1 && s.gantry_id != last) {
      r.sequence.push_back(s.gantry_id);
      if (!(s.distance_to_gantry_m >= 0.0 && s.distance_to_gantry_m <= 0.15 * kMetersPerMile + 1e-6))
        r.selection_out_of_range = true;
    }
    last = s.gantry_id;
  }
  return r;
}

std::vector<int> expected(Direction d, double mm_from, double mm_to) {
  std::vector<int> ids;
  const auto gantries = real_gantries();
  const auto lo = std::min(mm_from, mm_to), hi = std::max(mm_from, mm_to);
  for (const auto* g : gantries.in_travel_order(d))
    if (g->mile_marker >= lo && g->mile_marker <= hi) ids.push_back(g->id);
  return ids;
}

LatLon offset(const LatLon& p, double azi_deg, double d_m) {
  double lat, lon;
  GeographicLib::Geodesic::WGS84().Direct(p.lat_deg, p.lon_deg, azi_deg, d_m, lat, lon);
  return {lat, lon};
}

}  // namespace

TEST(Selector, WestboundMM70To53SelectsWestboundGantriesInOrder) {
  auto est = make();
  const auto line = real_line();
  const auto run = drive(est, track(line, 70.0, 53.0, 30.0));
  const auto want = expected(Direction::West, 70.0, 53.0);
  ASSERT_EQ(want.size(), 33u);  // 34 westbound gantries, one (MM 70.33) behind the start
  EXPECT_EQ(run.sequence, want);
  for (int id : run.sequence) EXPECT_EQ(real_gantries().find(id)->direction, Direction::West) << id;
  EXPECT_FALSE(run.selection_out_of_range);
  EXPECT_EQ(est.gps_counters().rejected(), 0u);
}

TEST(Selector, EastboundMM53To70SelectsEastboundGantriesInOrder) {
  auto est = make();
  const auto run = drive(est, track(real_line(), 53.0, 70.0, 25.0));
  const auto want = expected(Direction::East, 53.0, 70.0);
  ASSERT_EQ(want.size(), 33u);
  EXPECT_EQ(run.sequence, want);
  for (int id : run.sequence) EXPECT_EQ(real_gantries().find(id)->direction, Direction::East) << id;
  EXPECT_FALSE(run.selection_out_of_range);
}

TEST(Selector, AtTenHertzInStopAndGoTheSequenceIsTheSame) {
  auto est = make();
  const auto line = real_line();
  std::vector<GpsFix> fixes;
  double t = 0, mm = 62.0;
  // 2 m/s crawl for 60 s, 0 m/s for 30 s, then 20 m/s: jams on I-24 westbound.
  for (; t < 60; t += 0.1, mm -= 0.2 / kMetersPerMile) fixes.push_back({t, line.position(mm), 0});
  for (; t < 90; t += 0.1) fixes.push_back({t, line.position(mm), 0});
  for (; mm > 58.0; t += 0.1, mm -= 2.0 / kMetersPerMile) fixes.push_back({t, line.position(mm), 0});
  const auto run = drive(est, fixes);
  EXPECT_EQ(run.sequence, expected(Direction::West, 62.0, 58.0));
  EXPECT_EQ(est.state(t).direction, Direction::West);
}

TEST(Selector, OutsideThePolygonNothingIsSelected) {
  auto est = make();
  const auto line = real_line();
  auto fixes = track(line, 70.0, 53.0, 30.0);
  // The same drive on a road 3 km to the north-east, parallel to I-24.
  for (auto& f : fixes) f.position = offset(f.position, 45.0, 3000.0);
  const auto run = drive(est, fixes);
  EXPECT_EQ(run.fixes_in_corridor, 0);
  EXPECT_TRUE(run.sequence.empty());
  const auto s = est.state(fixes.back().t_s);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.invalid_reason, "outside corridor");
  EXPECT_TRUE(std::isnan(s.vehicle_mile_marker));
}

TEST(Selector, LeavingTheCorridorDropsTheGantry) {
  auto est = make();
  const auto line = real_line();
  auto fixes = track(line, 60.0, 59.0, 30.0);
  drive(est, fixes);
  ASSERT_NE(est.state(fixes.back().t_s).gantry_id, -1);
  GpsFix off = fixes.back();
  for (int i = 1; i <= 100; ++i) {  // exit the road northwards at 30 m/s
    off.t_s += 1.0;
    off.position = offset(off.position, 20.0, 30.0);
    est.on_fix(off);
  }
  const auto s = est.state(off.t_s);
  EXPECT_FALSE(s.in_corridor);
  EXPECT_EQ(s.gantry_id, -1);
}

TEST(Selector, StartBetweenGantriesSelectsNothingUntilTheNextIsInRange) {
  auto est = make();
  const auto line = real_line();
  // Westbound gantries 54 (MM 60.65) and 74 (MM 60.13): start half-way, at MM 60.39.
  const auto fixes = track(line, 60.39, 60.0, 30.0);
  bool saw_none_in_range = false;
  for (const auto& f : fixes) {
    est.on_fix(f);
    const auto s = est.state(f.t_s);
    const double to_74 = (s.vehicle_mile_marker - 60.13) * kMetersPerMile;
    if (s.direction == Direction::West && to_74 > 0.15 * kMetersPerMile + 20) {
      EXPECT_EQ(s.gantry_id, -1);
      EXPECT_EQ(s.invalid_reason, "no gantry in range");
      saw_none_in_range = true;
    }
    if (to_74 < 0.15 * kMetersPerMile - 20) EXPECT_EQ(s.gantry_id, 74);
  }
  EXPECT_TRUE(saw_none_in_range);
}

TEST(Selector, PassedGantryIsHeldUntilTheNextComesInRange) {
  auto est = make();
  const auto line = real_line();
  // Westbound 53 (MM 59.44) then 52 (MM 58.96): 0.48 mi apart, so after passing 53 there is
  // a stretch of 0.33 mi where 53 is behind and 52 not yet in range.
  const auto fixes = track(line, 59.7, 58.9, 20.0);
  bool held_behind = false;
  for (const auto& f : fixes) {
    est.on_fix(f);
    const auto s = est.state(f.t_s);
    if (s.gantry_id == 53 && s.distance_to_gantry_m < -100) held_behind = true;
    if (s.vehicle_mile_marker < 58.96 + 0.15 - 0.01) EXPECT_EQ(s.gantry_id, 52);
  }
  EXPECT_TRUE(held_behind);
}

TEST(Selector, UTurnDropsTheOtherDirectionsGantry) {
  auto est = make();
  const auto line = real_line();
  auto west = track(line, 62.0, 60.5, 25.0);
  drive(est, west);
  const auto before = est.state(west.back().t_s);
  ASSERT_EQ(before.direction, Direction::West);
  ASSERT_EQ(real_gantries().find(before.gantry_id)->direction, Direction::West);
  // Turn around (a median crossover) and drive eastbound.
  auto east = track(line, 60.5, 62.5, 25.0, 1.0, west.back().t_s + 5.0);
  std::vector<int> after;
  for (const auto& f : east) {
    est.on_fix(f);
    const auto s = est.state(f.t_s);
    if (s.direction == Direction::East) {
      if (s.gantry_id != -1) {
        EXPECT_EQ(real_gantries().find(s.gantry_id)->direction, Direction::East) << s.gantry_id;
        if (after.empty() || after.back() != s.gantry_id) after.push_back(s.gantry_id);
      }
    }
  }
  EXPECT_EQ(after, expected(Direction::East, 60.6, 62.5));  // 15 (60.78), 16, 17, 18 (62.49)
}

TEST(Selector, SingleGpsJumpIsRejectedAndCounted) {
  auto est = make();
  const auto line = real_line();
  auto fixes = track(line, 65.0, 64.0, 30.0);
  // Fix 20 is 8 km away (a multipath glitch); the track goes on as before.
  fixes[20].position = line.position(60.0);
  std::vector<int> seen;
  for (const auto& f : fixes) {
    est.on_fix(f);
    const int id = est.state(f.t_s).gantry_id;
    if (id != -1 && (seen.empty() || seen.back() != id)) seen.push_back(id);
  }
  EXPECT_EQ(est.gps_counters().jump, 1u);
  EXPECT_EQ(est.gps_counters().reanchored, 0u);
  EXPECT_EQ(seen, expected(Direction::West, 65.0, 64.0));
}

TEST(Selector, ConfirmedJumpRestartsDirectionAndGantry) {
  auto est = make();
  const auto line = real_line();
  auto a = track(line, 66.0, 65.0, 30.0);
  drive(est, a);
  ASSERT_NE(est.state(a.back().t_s).gantry_id, -1);
  // After a 60 s outage the car is 10 km further on, eastbound (it turned at an exit).
  auto b = track(line, 57.8, 59.0, 30.0, 1.0, a.back().t_s + 60.0);
  std::vector<int> seen;
  for (const auto& f : b) {
    est.on_fix(f);
    const auto s = est.state(f.t_s);
    // Until the jump is confirmed the state keeps the old gantry; record from then on.
    if (est.gps_counters().reanchored == 0) continue;
    if (s.gantry_id != -1 && (seen.empty() || seen.back() != s.gantry_id)) seen.push_back(s.gantry_id);
  }
  EXPECT_GE(est.gps_counters().jump, 1u);
  EXPECT_EQ(est.gps_counters().reanchored, 1u);
  EXPECT_EQ(est.state(b.back().t_s).direction, Direction::East);
  EXPECT_EQ(seen, expected(Direction::East, 57.9, 59.0));  // 9, 10, 11
}

TEST(Estimator, LimitValidThenStaleWithReason) {
  EstimatorConfig cfg;
  cfg.staleness_s = 10.0;
  VslStateEstimator est(real_line(), real_fence(), real_gantries(), cfg);
  const auto line = real_line();
  const auto fixes = track(line, 61.4, 61.2, 10.0);  // westbound towards gantry 55 (MM 61.25)
  double t = 0;
  for (const auto& f : fixes) {
    est.on_fix(f);
    t = f.t_s;
  }
  auto s = est.state(t);
  ASSERT_EQ(s.gantry_id, 55);
  EXPECT_EQ(s.invalid_reason, "no feed response yet");
  FetchOutcome ok{t, true, "", parse_feed(R"({"55": {"mph": 45, "posted_at": 3.0}})", {FeedLayout::Project}, {})};
  est.on_fetch(ok);
  s = est.state(t);
  EXPECT_TRUE(s.valid);
  EXPECT_DOUBLE_EQ(s.posted_limit_mph, 45.0);
  EXPECT_NEAR(s.posted_limit_mps, 20.1168, 1e-9);
  EXPECT_DOUBLE_EQ(s.age_s, 0.0);
  est.on_fetch({t + 5, false, "timeout", {}});
  s = est.state(t + 1.9);  // GPS still fresh (2 s timeout)
  EXPECT_TRUE(s.valid);
  // Fixes keep coming, car parked: at t + 10.5 the limit is stale.
  GpsFix parked = fixes.back();
  parked.t_s = t + 10.5;
  est.on_fix(parked);
  s = est.state(t + 10.5);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.invalid_reason, "feed stale: timeout");
  EXPECT_DOUBLE_EQ(s.posted_limit_mph, 45.0);  // last good value still shown, flagged invalid
  EXPECT_NEAR(s.age_s, 10.5, 1e-9);
  // And without fixes for 3 s the GPS is the reason.
  s = est.state(t + 13.5);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.invalid_reason.rfind("no GPS fix for", 0), 0u) << s.invalid_reason;
}

TEST(Selector, ReenteringAfterTurningOutsideUsesTheNewDirection) {
  auto est = make();
  const auto line = real_line();
  // Eastbound out of the corridor's east end (MM 70.54) to MM 70.9, turn there, come back in.
  const auto east_out = track(line, 70.2, 70.9, 30.0);
  const auto west_in = track(line, 70.9, 70.2, 30.0, 1.0, east_out.back().t_s + 20.0);
  drive(est, east_out);
  EXPECT_FALSE(est.state(east_out.back().t_s).in_corridor);
  EXPECT_EQ(est.state(east_out.back().t_s).direction, Direction::Unknown);
  std::vector<int> seen;
  for (const auto& f : west_in) {
    est.on_fix(f);
    const auto s = est.state(f.t_s);
    if (s.in_corridor && s.direction != Direction::Unknown) EXPECT_EQ(s.direction, Direction::West);
    if (s.gantry_id != -1 && (seen.empty() || seen.back() != s.gantry_id)) seen.push_back(s.gantry_id);
  }
  EXPECT_EQ(seen, std::vector<int>({73}));  // westbound MM 70.33; never eastbound 33 (MM 69.57 is beyond)
}
