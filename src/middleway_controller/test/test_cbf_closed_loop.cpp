// Closed-loop tests of the barrier with a point-mass ego and lead (test/point_mass_loop.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "point_mass_loop.h"

using namespace middleway_controller;

using namespace middleway_controller::point_mass;

// Lead braking the actuators can follow: the spacing stays at or above t_min v + s_min
// (to a discretisation tolerance of 5 cm at 50 Hz).
TEST(CbfClosedLoop, StartingInsideTheSafeSetTheTimeGapHoldsForFollowableBraking) {
  for (double lead_decel : {-1.0, -2.0, -3.0}) {
    // ego 25 m/s at 2 s + 15 m + 5 m behind a lead at 25 m/s, wanting 30 m/s (pushes on the barrier);
    // the lead brakes from t = 5 s to 15 m/s, then holds
    const double t_brake_s = 10.0 / -lead_decel;
    LoopResult r = simulate(25.0, 25.0, 70.0, 30.0, 60.0,
                     [&](double t) { return brakeTo(t, 5.0, lead_decel, 5.0 + t_brake_s); });
    std::printf("lead decel %.1f: min gap %.2f m, min h %.3f m, clamp saturated %d\n", lead_decel,
                r.min_gap_m, r.min_h_m, r.clamp_saturated);
    EXPECT_FALSE(r.clamp_saturated) << lead_decel;
    EXPECT_GE(r.min_h_m, -0.05) << lead_decel;
    EXPECT_GT(r.min_gap_m, 15.0);
  }
}

// A cut-in below the safe set at equal speed: the barrier allows h to recover no slower than
// h0 e^{-k t} (hdot >= -k h), k = 0.1 /s.
TEST(CbfClosedLoop, AfterACutInTheSpacingRecoversAtTheBarriersRate) {
  // ego 25 m/s, lead cuts in at 30 m with the same speed: h0 = 30 - 65 = -35 m, u_tg = -1.75
  LoopResult r = simulate(25.0, 25.0, 30.0, 25.0, 40.0, [](double) { return 0.0; });
  std::printf("cut-in: min gap %.2f m, min h/(h0 e^-kt) %.3f, final h %.2f m\n", r.min_gap_m, r.min_h_ratio, r.final_h_m);
  EXPECT_FALSE(r.clamp_saturated);
  // |h(t)| <= |h0| e^{-kt} (ratio >= 1) up to the jerk limit's first 0.35 s of lag
  EXPECT_GE(r.min_h_ratio, 0.97);
  EXPECT_GT(r.final_h_m, -35.0 * std::exp(-0.1 * 40.0) - 0.5);
  EXPECT_GE(r.min_gap_m, 30.0 - 1e-9);  // it opens the gap, never closes it
}

// Where the clamp makes the barrier infeasible: a lead braking to rest from 30 m/s harder than
// the ego's -3.5 m/s^2. The barrier cannot hold h >= 0; each case says so (clamp_saturated)
// and measures the worst spacing instead of hiding it. At the paper's gains (k = 0.1) the
// barrier reacts to the closing speed, not to the lead's deceleration, so it starts braking
// late: the figures below are measured by this test and quoted in README.md.
TEST(CbfClosedLoop, InfeasibleWhenTheLeadOutbrakesTheClampWorstSpacingMeasured) {
  struct Case { double lead_decel; double worst_gap_m; };
  // worst_gap_m: measured with this simulation (50 Hz, ideal actuator, both barriers). A
  // negative gap is a collision: at -6 and -8 m/s^2 the paper's barrier does not prevent it.
  for (const Case& c : {Case{-4.0, 14.94}, Case{-5.0, 7.93}, Case{-6.0, -0.79}, Case{-8.0, -12.96}}) {
    const double t_stop = 30.0 / -c.lead_decel;
    LoopResult r = simulate(30.0, 30.0, 75.0, 30.0, 25.0, [&](double t) { return brakeTo(t, 2.0, c.lead_decel, 2.0 + t_stop); });
    std::printf("lead %.1f m/s^2 to rest from 30 m/s at 75 m: worst gap %.2f m, worst h %.2f m, clamp saturated %d\n",
                c.lead_decel, r.min_gap_m, r.min_h_m, r.clamp_saturated);
    EXPECT_TRUE(r.clamp_saturated) << c.lead_decel;  // infeasible: the barrier asked for less than -3.5
    EXPECT_LT(r.min_h_m, 0.0) << c.lead_decel;       // and the time gap was violated
    EXPECT_NEAR(r.min_gap_m, c.worst_gap_m, 0.05) << c.lead_decel;
  }
}

// A cut-in in slow traffic closing at 3 m/s: the deployment's collision barrier binds (below the
// time-gap bound and above the clamp) and keeps at least the spacing of the time-gap barrier
// alone (measured: 15.03 m against 15.01 m; the gain is small at the paper's k1 = k2 = 0.5).
TEST(CbfClosedLoop, CollisionBarrierKeepsMoreSpacingInASlowCloseCutIn) {
  SpeedControllerConfig with, without;
  without.cbf.collision_barrier = false;
  LoopResult a = simulate(8.0, 5.0, 18.0, 8.0, 20.0, [](double) { return 0.0; }, with);
  LoopResult b = simulate(8.0, 5.0, 18.0, 8.0, 20.0, [](double) { return 0.0; }, without);
  std::printf("slow cut-in (18 m, ego 8 m/s, lead 5 m/s): worst gap %.2f m with u_ca, %.2f m without\n", a.min_gap_m,
              b.min_gap_m);
  EXPECT_FALSE(a.clamp_saturated);
  EXPECT_GE(a.min_gap_m, b.min_gap_m);
  EXPECT_GT(b.min_gap_m, 0.0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
