// The fleet (core/fleet.h) against hand calculations from the radar model's documented rules
// (RadarParams: 150 m range, |lateral| <= 6 m with 3.66 m lanes, i.e. the ego's and the
// adjacent lanes; lateral blend over 2 s after a lane change) and the run's metric rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "middleway_sim/core/fleet.h"

using namespace middleway_sim;

namespace {
// SUMO's lanes as middleway_sumo's network has them: 3.2 m wide, the leftmost centred at y = -1.6.
constexpr double kW = 3.2;
double laneY(int lane) { return -1.6 - (lane - 1) * kW; }

FleetTrafficVehicle veh(int id, double x, int lane, double v, bool visible = true) {
  FleetTrafficVehicle t;
  t.id = id;
  t.x_m = x;
  t.y_m = laneY(lane);
  t.speed_mps = v;
  t.radar_visible = visible;
  return t;
}

struct EgoRun {
  Fleet fleet{FleetConfig{}};
  int ego = -1;
  std::vector<Fleet::Command> last;
  EgoRun() {
    ego = fleet.addVehicle(4.6, true, 11);
    fleet.setGantries({50.0});
  }
  // steps with the ego at 25 m/s in lane 2 and `other` (id 1) placed by f(step)
  std::uint32_t observations(int steps, const std::function<FleetTrafficVehicle(int)>& other, double t0 = 0.0) {
    std::uint32_t n = 0;
    for (int k = 0; k < steps; ++k) {
      std::vector<FleetTrafficVehicle> traffic{veh(ego, 100.0, 2, 25.0), other(k)};
      FleetControlledInput c;
      c.traffic_index = 0;
      last = fleet.step(t0 + 0.1 * k, traffic, {c}, {24.0}, true);
      n = last.at(0).state->num_observations;
    }
    return n;
  }
};
}  // namespace

TEST(Fleet, LaneFromTheSimulatorsLateralPosition) {
  Fleet f{FleetConfig{}};
  EXPECT_EQ(f.laneOf(-1.6), 1);
  EXPECT_EQ(f.laneOf(-4.8), 2);
  EXPECT_EQ(f.laneOf(-11.2), 4);
  EXPECT_EQ(f.laneOf(-12.8), 5);  // an acceleration lane right of lane 4
}

TEST(Fleet, RadarSeesOwnAndAdjacentLanesWithinRangeOnly) {
  // a faster vehicle 1 lane to the left, 45 m ahead: seen in both cycles of every step after
  // the first (the first radar cycles have no ego speed yet): 2 x 19 = 38 detections, less the
  // 2 % dropouts that openpilot's score hold does not cover (none expected beyond a few)
  {
    EgoRun r;
    r.fleet.addVehicle(4.8, false, 0);
    const auto n = r.observations(20, [](int) { return veh(1, 150.0, 1, 30.0); });
    EXPECT_GE(n, 34u);
    EXPECT_LE(n, 38u);
  }
  // two lanes to the right: lateral 2 x 3.66 = 7.32 m > 6 m, never seen
  {
    EgoRun r;
    r.fleet.addVehicle(4.8, false, 0);
    EXPECT_EQ(r.observations(20, [](int) { return veh(1, 150.0, 4, 30.0); }), 0u);
  }
  // beyond range: rear bumper 151 m ahead
  {
    EgoRun r;
    r.fleet.addVehicle(4.8, false, 0);
    EXPECT_EQ(r.observations(20, [](int) { return veh(1, 100.0 + 151.0 + 4.8, 2, 30.0); }), 0u);
  }
  // on a ramp (not radar-visible), even in the ego's lane
  {
    EgoRun r;
    r.fleet.addVehicle(4.8, false, 0);
    EXPECT_EQ(r.observations(20, [](int) { return veh(1, 150.0, 2, 30.0, false); }), 0u);
  }
}

TEST(Fleet, LateralBlendAfterALaneChange) {
  // lane 4 -> lane 3, seen at the step t = 0.1 s (the change happened after t = 0, where the
  // blend starts): the model blends the lateral offset from 7.32 m to 3.66 m over 2 s, so it
  // stays above 6 m until (7.32 - 6) / 3.66 x 2 s = 0.72 s: in the steps up to t = 0.6 s
  // (lateral 7.32 - 0.3 x 3.66 = 6.22 m) the vehicle is not seen
  EgoRun r;
  r.fleet.addVehicle(4.8, false, 0);
  const auto n = r.observations(7, [](int k) { return veh(1, 150.0, k == 0 ? 4 : 3, 30.0); });
  EXPECT_EQ(n, 0u);
  // from t = 0.8 s on (lateral < 6 m) it is
  const auto later = r.observations(15, [](int) { return veh(1, 150.0, 3, 30.0); }, 0.7);
  EXPECT_GT(later, 0u);
}

TEST(Fleet, CommandIsTheNextStepsSpeed) {
  EgoRun r;
  r.fleet.addVehicle(4.8, false, 0);
  r.observations(3, [](int) { return veh(1, 150.0, 1, 30.0); });
  const auto& c = r.last.at(0);
  ASSERT_TRUE(c.state);
  const double u = c.state->command_published ? c.state->u_mps2 : 0.0;
  EXPECT_DOUBLE_EQ(c.speed_mps, std::max(0.0, 25.0 + u * 0.1));
}

TEST(Fleet, MetricsOfTheControlledVehicles) {
  // ego at 25 m/s past the gantry posting 24 m/s: above the limit (+0.5 tolerance) by the
  // paper's rule, not compliant; lead gap 20 m (SUMO's, without the 2.5 m minGap) -> 22.5 m,
  // headway 22.5 / 25 = 0.9 s; a human follower braking at -3.5 m/s^2 counts, a controlled one not
  Fleet f{FleetConfig{}};
  const int ego = f.addVehicle(4.6, true, 3);
  const int lead = f.addVehicle(4.8, false, 0);
  const int human = f.addVehicle(4.8, false, 0);
  const int ctl = f.addVehicle(4.6, true, 4);
  f.setGantries({50.0});
  auto t_lead = veh(lead, 100.0 + 20.0 + 2.5 + 4.8, 2, 24.0);
  auto t_human = veh(human, 60.0, 2, 25.0);
  t_human.accel_mps2 = -3.5;
  auto t_ctl = veh(ctl, 60.0, 3, 25.0);
  t_ctl.accel_mps2 = -3.5;
  std::vector<FleetTrafficVehicle> traffic{veh(ego, 100.0, 2, 25.0), t_lead, t_human, t_ctl};
  FleetControlledInput c;
  c.traffic_index = 0;
  c.leader_valid = true;
  c.leader_index = 1;
  c.leader_gap_m = 20.0;
  c.follower_index = 2;
  f.step(0.0, traffic, {c}, {24.0});
  c.follower_index = 3;
  f.step(0.1, traffic, {c}, {24.0});
  const FleetMetrics& m = f.metrics();
  EXPECT_EQ(m.ctrl_steps, 2u);
  EXPECT_EQ(m.paper_above, 2u);
  EXPECT_EQ(m.paper_at + m.paper_below + m.ctrl_compliant, 0u);
  EXPECT_DOUBLE_EQ(m.min_gap_m, 22.5);
  EXPECT_DOUBLE_EQ(m.min_headway_s, 0.9);
  EXPECT_EQ(m.hard_brakes_behind, 1u);
}

TEST(Fleet, DriverTakesOverOnceTheWarningHasLastedTheReactionTime) {
  // A stopped lead 10 m ahead (SUMO's gap) of the ego at 25 m/s: full ACC braking (3.5 m/s^2)
  // needs 25^2 / 7 = 89 m, so a contact is predicted and the warning comes on. The driver has
  // taken over from driver_reaction_s (here 0.5 s = 5 steps) after the warning came on, while it
  // stays on; the vehicle's speeds are held, so the warning does not go off in this run.
  FleetConfig cfg;
  cfg.driver_reaction_s = 0.5;
  Fleet f{cfg};
  const int ego = f.addVehicle(4.6, true, 5);
  const int lead = f.addVehicle(4.8, false, 0);
  f.setGantries({50.0});
  std::vector<bool> fcw, driver;
  for (int k = 0; k < 30; ++k) {
    std::vector<FleetTrafficVehicle> traffic{veh(ego, 100.0, 2, 25.0), veh(lead, 100.0 + 10.0 + 2.5 + 4.8, 2, 0.0)};
    FleetControlledInput c;
    c.traffic_index = 0;
    c.leader_valid = true;
    c.leader_index = 1;
    c.leader_gap_m = 10.0;
    const auto cmds = f.step(0.1 * k, traffic, {c}, {24.0}, true);
    fcw.push_back(cmds.at(0).state->fcw);
    driver.push_back(cmds.at(0).driver);
  }
  const auto on = std::find(fcw.begin(), fcw.end(), true);
  ASSERT_NE(on, fcw.end()) << "no warning: the scenario does not test the takeover";
  const int k_on = int(on - fcw.begin());
  ASSERT_LE(k_on, 20);
  for (int k = 0; k < 30; ++k) {
    ASSERT_EQ(bool(fcw[k]), k >= k_on) << "step " << k;
    EXPECT_EQ(bool(driver[k]), k >= k_on + 5) << "step " << k << ", warning from step " << k_on;
  }
  EXPECT_EQ(f.metrics().driver_takeovers, 1u);
  EXPECT_EQ(f.metrics().driver_steps, std::uint64_t(30 - k_on - 5));
}

TEST(Fleet, RefusesABadDriverReactionTime) {
  for (const double bad : {std::nan(""), -0.1, 11.0, double(INFINITY)}) {
    FleetConfig cfg;
    cfg.driver_reaction_s = bad;
    EXPECT_THROW(Fleet{cfg}, std::invalid_argument) << bad;
  }
}

// Every numeric parameter: NaN, both infinities and a value just outside its range stop the
// fleet with a message naming the parameter; the defaults are accepted.
TEST(Fleet, RefusesEveryBadNumericParameter) {
  struct Case {
    const char* name;
    double FleetConfig::*field;
    double outside;
  };
  const Case cases[] = {{"sim_lane_width_m", &FleetConfig::sim_lane_width_m, 0.4},
                        {"set_speed_mps", &FleetConfig::set_speed_mps, -0.1},
                        {"step_s", &FleetConfig::step_s, 1.5},
                        {"radar_period_s", &FleetConfig::radar_period_s, 0.2},  // above the 0.1 s step
                        {"min_gap_m", &FleetConfig::min_gap_m, -0.1},
                        {"paper_rule_tol_mps", &FleetConfig::paper_rule_tol_mps, 5.1},
                        {"hard_brake_mps2", &FleetConfig::hard_brake_mps2, 0.1},
                        {"headway_min_speed_mps", &FleetConfig::headway_min_speed_mps, -1.0},
                        {"driver_reaction_s", &FleetConfig::driver_reaction_s, 10.5}};
  EXPECT_NO_THROW(Fleet{FleetConfig{}});
  for (const Case& c : cases) {
    for (const double bad : {std::nan(""), double(INFINITY), -double(INFINITY), c.outside}) {
      FleetConfig cfg;
      cfg.*c.field = bad;
      try {
        Fleet f(cfg);
        ADD_FAILURE() << c.name << " = " << bad << " accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
      }
    }
  }
  FleetConfig cfg;
  cfg.leftmost_lane_y_m = std::nan("");
  EXPECT_THROW(Fleet{cfg}, std::invalid_argument);
  // the radar's ranges, which bound each vehicle's view
  for (double RadarParams::*field : {&RadarParams::max_range_m, &RadarParams::lead_max_range_m}) {
    for (const double bad : {std::nan(""), double(INFINITY), -double(INFINITY), 0.5}) {
      FleetConfig rc;
      rc.radar.*field = bad;
      try {
        Fleet f(rc);
        ADD_FAILURE() << "radar range = " << bad << " accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("range_m"), std::string::npos) << e.what();
      }
    }
  }
}

// The ACC's lead: SUMO's leader (searched along the route), unless the radar has a different
// vehicle nearer in the ego's lane (the off-ramp diverge: the through vehicle ahead). Hand
// calculations: gap = x - length - ego x (front bumpers at x), SUMO's gap + the 2.5 m minGap.
namespace {
struct LeadCase {
  Fleet fleet{FleetConfig{}};
  int ego = -1;
  LeadCase() {
    ego = fleet.addVehicle(4.6, true, 21);
    fleet.setGantries({50.0});
  }
  // one step: the ego at x = 100 m, 25 m/s, lane 2; `others` given with their ids
  middleway_controller::PipelineState step(const std::vector<FleetTrafficVehicle>& others, const FleetControlledInput& sumo) {
    std::vector<FleetTrafficVehicle> traffic{veh(ego, 100.0, 2, 25.0)};
    traffic.insert(traffic.end(), others.begin(), others.end());
    FleetControlledInput c = sumo;
    c.traffic_index = 0;
    return *fleet.step(0.0, traffic, {c}, {24.0}, true).at(0).state;
  }
};
FleetControlledInput noSumoLeader() { return FleetControlledInput{}; }
FleetControlledInput sumoLeader(int traffic_index, double gap_m) {
  FleetControlledInput c;
  c.leader_valid = true;
  c.leader_index = traffic_index;
  c.leader_gap_m = gap_m;
  return c;
}
}  // namespace

TEST(Fleet, LeadIsTheThroughVehicleAheadWhereSumosLeaderIsMissing) {
  LeadCase r;
  const int through = r.fleet.addVehicle(4.8, false, 0);
  // rear bumper 30 m ahead, standing, in the ego's lane; SUMO reports no leader
  const auto st = r.step({veh(through, 100.0 + 30.0 + 4.8, 2, 0.0)}, noSumoLeader());
  ASSERT_TRUE(st.lead_valid);
  EXPECT_NEAR(st.gap_m, 30.0, 1e-9);
  EXPECT_NEAR(st.v_lead_mps, 0.0, 1e-9);
  EXPECT_NEAR(r.fleet.metrics().min_gap_m, 30.0, 1e-9);
  EXPECT_EQ(r.fleet.metrics().radar_lead_steps, 1u);
}

TEST(Fleet, LeadIsTheNearerOfSumosLeaderAndTheRadars) {
  {  // SUMO's leader 47.5 + 2.5 = 50 m ahead, a different vehicle 30 m ahead in the lane: 30 m
    LeadCase r;
    const int far = r.fleet.addVehicle(4.8, false, 0);
    const int near = r.fleet.addVehicle(4.8, false, 0);
    const auto st = r.step({veh(far, 100.0 + 50.0 + 4.8, 2, 20.0), veh(near, 100.0 + 30.0 + 4.8, 2, 10.0)},
                           sumoLeader(1, 47.5));
    ASSERT_TRUE(st.lead_valid);
    EXPECT_NEAR(st.gap_m, 30.0, 1e-9);
    EXPECT_NEAR(st.v_lead_mps, 10.0, 1e-9);
  }
  {  // the same vehicle in both: SUMO's gap (20 + 2.5), not the radar's 22
    LeadCase r;
    const int lead = r.fleet.addVehicle(4.8, false, 0);
    const auto st = r.step({veh(lead, 100.0 + 22.0 + 4.8, 2, 20.0)}, sumoLeader(1, 20.0));
    ASSERT_TRUE(st.lead_valid);
    EXPECT_NEAR(st.gap_m, 22.5, 1e-9);
    EXPECT_EQ(r.fleet.metrics().radar_lead_steps, 0u);
  }
  {  // nearer, but in the adjacent lane, on a ramp (not radar-visible) or beyond the lead's
     // 250 m range: SUMO's leader, or none
    LeadCase r;
    const int lead = r.fleet.addVehicle(4.8, false, 0);
    const int side = r.fleet.addVehicle(4.8, false, 0);
    const int ramp = r.fleet.addVehicle(4.8, false, 0);
    auto st = r.step({veh(lead, 100.0 + 60.0 + 4.8, 2, 20.0), veh(side, 100.0 + 10.0 + 4.8, 3, 20.0),
                      veh(ramp, 100.0 + 10.0 + 4.8, 2, 20.0, false)},
                     sumoLeader(1, 57.5));
    ASSERT_TRUE(st.lead_valid);
    EXPECT_NEAR(st.gap_m, 60.0, 1e-9);
    LeadCase r2;
    const int beyond = r2.fleet.addVehicle(4.8, false, 0);
    st = r2.step({veh(beyond, 100.0 + 250.5 + 4.8, 2, 20.0)}, noSumoLeader());
    EXPECT_FALSE(st.lead_valid);
    EXPECT_EQ(r2.fleet.metrics().radar_lead_steps, 0u);
  }
}
