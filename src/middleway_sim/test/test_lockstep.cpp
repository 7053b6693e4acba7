// Lockstep tick arithmetic against hand calculations of roscpp's timer on simulated time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "middleway_sim/core/lockstep.h"
#include "middleway_sim/core/sim_node_config.h"

namespace ms = middleway_sim;

TEST(Lockstep, PeriodIsRosDurationOfTheRate) {
  // ros::Duration(1.0 / 30): 0 s + round(0.0333... * 1e9) ns.
  EXPECT_EQ(ms::timer_period_ns(30.0), 33333333);
  EXPECT_EQ(ms::timer_period_ns(10.0), 100000000);
  EXPECT_EQ(ms::timer_period_ns(0.5), 2000000000);
  EXPECT_EQ(ms::timer_period_ns(3.0), 333333333);
}

TEST(Lockstep, RefusesRatesThatAreNotFinitePositive) {
  for (double r : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 1e6})
    EXPECT_THROW(ms::timer_period_ns(r), std::invalid_argument) << r;
}

TEST(Lockstep, ThirtyHertzTicksOnTenMillisecondSteps) {
  // Due at n * 33333333 ns: the 3rd tick (99999999 ns) fires at the 10th step (100 ms), not
  // the 9th (90 ms); the 1st at the 4th step (40 ms >= 33.3 ms).
  const ms::TimerTicks t(ms::timer_period_ns(30.0));
  EXPECT_EQ(t.due_by(0), 0);
  EXPECT_EQ(t.due_by(ms::offset_ns(0.03)), 0);
  EXPECT_EQ(t.due_by(ms::offset_ns(0.04)), 1);
  EXPECT_EQ(t.due_by(ms::offset_ns(0.09)), 2);
  EXPECT_EQ(t.due_by(ms::offset_ns(0.10)), 3);
  // One simulated hour: 30 per second, the last at 3600 s - 1 ns * 120000 (below the hour).
  EXPECT_EQ(t.due_by(ms::offset_ns(3600.0)), 108000);
}

TEST(Lockstep, OffsetRoundsAccumulatedSteps) {
  double t = 0.0;
  for (int i = 0; i < 30; ++i) t += 0.01;  // 0.30000000000000004
  EXPECT_EQ(ms::offset_ns(t), 300000000);
}

TEST(SimNodeConfig, DefaultsAreValidWithTrafficData) {
  ms::SimNodeConfig c;
  c.rds = "x.csv";
  EXPECT_TRUE(ms::validate(c).ok());
  c.rds.clear();
  ASSERT_EQ(ms::validate(c).errors().size(), 1u);  // traffic without an RDS field
}

TEST(SimNodeConfig, EveryNumericParameterRefusesNanInfAndOutOfRange) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  struct P {
    const char* name;
    double ms::SimNodeConfig::*field;
    double out_of_range;
  };
  const P params[] = {{"duration_s", &ms::SimNodeConfig::duration_s, -1.0},
                      {"time_factor", &ms::SimNodeConfig::time_factor, -1.0},
                      {"truth_rate_hz", &ms::SimNodeConfig::truth_rate_hz, 0.0},
                      {"progress_period_s", &ms::SimNodeConfig::progress_period_s, 0.0},
                      {"wait_for_stack_s", &ms::SimNodeConfig::wait_for_stack_s, -5.0},
                      {"step_timeout_s", &ms::SimNodeConfig::step_timeout_s, 0.0},
                      {"sender_rate_hz", &ms::SimNodeConfig::sender_rate_hz, 0.0},
                      {"vsl_rate_hz", &ms::SimNodeConfig::vsl_rate_hz, -10.0}};
  for (const P& p : params) {
    for (double v : {nan, inf, -inf, p.out_of_range}) {
      ms::SimNodeConfig c;
      c.sim.traffic = false;
      c.*(p.field) = v;
      const auto e = ms::validate(c).errors();
      ASSERT_EQ(e.size(), 1u) << p.name << " = " << v;
      EXPECT_NE(e[0].find(std::string("'") + p.name + "'"), std::string::npos) << e[0];
    }
  }
  struct S {
    const char* name;
    double* (*field)(ms::SimNodeConfig&);
    double out_of_range;
  };
  const S sim_params[] = {
      {"start_mm", [](ms::SimNodeConfig& c) { return &c.sim.start_mm; }, 90.0},
      {"end_mm", [](ms::SimNodeConfig& c) { return &c.sim.end_mm; }, 40.0},
      {"initial_speed_mps", [](ms::SimNodeConfig& c) { return &c.sim.initial_speed_mps; }, -1.0},
      {"start_offset_s", [](ms::SimNodeConfig& c) { return &c.sim.field_t0_s; }, -1.0},
      {"gps_noise_m", [](ms::SimNodeConfig& c) { return &c.sim.gps_noise_m; }, -0.1},
      {"leader_gap_m", [](ms::SimNodeConfig& c) { return &c.sim.traffic_params.scripted_leader_gap_m; }, 0.0},
      {"radar_dropout_probability", [](ms::SimNodeConfig& c) { return &c.sim.radar.dropout_probability; }, 1.5},
      {"radar_long_noise_m", [](ms::SimNodeConfig& c) { return &c.sim.radar.long_noise_m; }, -1.0},
      {"radar_speed_noise_mps", [](ms::SimNodeConfig& c) { return &c.sim.radar.speed_noise_mps; }, -1.0}};
  for (const S& p : sim_params) {
    for (double v : {nan, inf, -inf, p.out_of_range}) {
      ms::SimNodeConfig c;
      c.sim.traffic = false;
      *p.field(c) = v;
      const auto e = ms::validate(c).errors();
      ASSERT_GE(e.size(), 1u) << p.name << " = " << v;
      EXPECT_NE(e[0].find(std::string("'") + p.name + "'"), std::string::npos) << e[0];
    }
  }
  ms::SimNodeConfig c;
  c.sim.traffic = false;
  c.sim.ego_lane = 5;
  EXPECT_EQ(ms::validate(c).errors().size(), 1u);
  c.sim.ego_lane = 2;
  c.seed = -1;
  EXPECT_EQ(ms::validate(c).errors().size(), 1u);
  c.seed = 1;
  c.sim.end_mm = 70.0;  // not below start_mm 69.9
  EXPECT_EQ(ms::validate(c).errors().size(), 1u);
}
