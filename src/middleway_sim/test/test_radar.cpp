#include <gtest/gtest.h>

#include <cmath>

#include "middleway_sim/core/radar_model.h"

using namespace middleway_sim;

namespace {
Vehicle at(int id, int lane, double gap_m, double speed) {
  Vehicle v;
  v.id = id;
  v.lane = v.from_lane = lane;
  v.position_m = gap_m + v.length_m;  // ego at 0: gap to its rear bumper
  v.speed_mps = speed;
  return v;
}
RadarParams exact() {
  RadarParams p;
  p.long_noise_m = p.lat_noise_m = p.speed_noise_mps = 0.0;
  p.dropout_probability = 0.0;
  return p;
}
const RadarTrackSim* find(const std::array<RadarTrackSim, 16>& s, int id) {
  for (const auto& t : s) if (t.vehicle_id == id) return &t;
  return nullptr;
}
}  // namespace

TEST(RadarModel, SeesTheLeaderAndAdjacentLanesWithinRange) {
  RadarModel radar(exact());
  const std::vector<Vehicle> vs = {at(1, 2, 40, 20), at(2, 1, 60, 30), at(3, 3, 10, 25),
                                   at(4, 2, 200, 20), at(5, 4, 30, 20)};
  const auto scan = radar.scan(0.0, vs, 0.0, 25.0, 0.0, 2);
  const auto* lead = find(scan, 1);
  ASSERT_NE(lead, nullptr);
  EXPECT_TRUE(lead->valid);
  EXPECT_TRUE(lead->new_track);
  EXPECT_NEAR(lead->long_dist_m, 40.0, 1e-9);
  EXPECT_NEAR(lead->lat_dist_m, 0.0, 1e-9);
  EXPECT_NEAR(lead->rel_speed_mps, -5.0, 1e-9);
  ASSERT_NE(find(scan, 2), nullptr);
  EXPECT_NEAR(find(scan, 2)->lat_dist_m, 3.66, 1e-9);  // lane 1 is to the left
  ASSERT_NE(find(scan, 3), nullptr);
  EXPECT_NEAR(find(scan, 3)->lat_dist_m, -3.66, 1e-9);
  EXPECT_EQ(find(scan, 4), nullptr);  // beyond 150 m
  EXPECT_EQ(find(scan, 5), nullptr);  // two lanes over
  int valid = 0;
  for (const auto& t : scan) valid += t.valid;
  EXPECT_EQ(valid, 3);
}

TEST(RadarModel, VehiclesKeepTheirSlotAndAreNewOnlyOnce) {
  RadarModel radar(exact());
  std::vector<Vehicle> vs = {at(1, 2, 40, 20), at(2, 1, 60, 30)};
  const auto a = radar.scan(0.0, vs, 0.0, 25.0, 0.0, 2);
  int slot1 = -1;
  for (int i = 0; i < 16; ++i) if (a[i].vehicle_id == 1) slot1 = i;
  vs.insert(vs.begin(), at(7, 3, 5, 25));  // a nearer vehicle appears
  const auto b = radar.scan(0.05, vs, 0.0, 25.0, 0.0, 2);
  EXPECT_EQ(b[slot1].vehicle_id, 1);
  EXPECT_FALSE(b[slot1].new_track);
  EXPECT_TRUE(find(b, 7)->new_track);
}

TEST(RadarModel, AtMostSixteenNearestTracks) {
  RadarModel radar(exact());
  std::vector<Vehicle> vs;
  for (int i = 0; i < 30; ++i) vs.push_back(at(i, 1 + i % 3, 5.0 + 4.0 * i, 25));
  const auto scan = radar.scan(0.0, vs, 0.0, 25.0, 0.0, 2);
  for (const auto& t : scan) {
    ASSERT_GE(t.vehicle_id, 0);
    EXPECT_LT(t.vehicle_id, 16);
  }
}

TEST(RadarModel, DropoutsAndNoiseFollowTheirParameters) {
  RadarParams p;
  p.dropout_probability = 0.3;
  p.long_noise_m = 0.5;
  RadarModel radar(p);
  const std::vector<Vehicle> vs = {at(1, 2, 40, 20)};
  int dropped = 0;
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const auto s = radar.scan(i * 0.05, vs, 0.0, 25.0, 0.0, 2);
    const auto* t = find(s, 1);
    ASSERT_NE(t, nullptr);
    dropped += !t->valid;
    sum += t->long_dist_m;
    sum2 += t->long_dist_m * t->long_dist_m;
  }
  EXPECT_NEAR(double(dropped) / n, 0.3, 0.03);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 40.0, 0.05);
  EXPECT_NEAR(sd, 0.5, 0.05);
}

TEST(RadarModel, LateralPositionBlendsOverALaneChange) {
  RadarModel radar(exact());
  Vehicle v = at(1, 2, 30, 20);
  v.from_lane = 3;
  v.lane_change_t_s = 10.0;
  const auto mid = radar.scan(11.0, {v}, 0.0, 20.0, 0.0, 2);
  EXPECT_NEAR(find(mid, 1)->lat_dist_m, -3.66 / 2, 1e-9);
  const auto done = radar.scan(12.5, {v}, 0.0, 20.0, 0.0, 2);
  EXPECT_NEAR(find(done, 1)->lat_dist_m, 0.0, 1e-9);
}

TEST(RadarModel, LeadIsTheNearestInTheEgoLaneOr252) {
  RadarModel radar(exact());
  const auto none = radar.lead({at(2, 1, 30, 20)}, 0.0, 20.0, 2);
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.distance_m, 252.0);
  const auto lead = radar.lead({at(1, 2, 80, 20), at(3, 2, 30, 15), at(2, 1, 10, 20)}, 0.0, 20.0, 2);
  ASSERT_TRUE(lead.valid);
  EXPECT_EQ(lead.vehicle_id, 3);
  EXPECT_NEAR(lead.distance_m, 30.0, 1e-9);
  EXPECT_NEAR(lead.rel_speed_mps, -5.0, 1e-9);
}
