// Closed-loop tests of the barrier with a point-mass ego and lead (test/point_mass_loop.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "middleway_controller/core/forward_collision_warning.h"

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

// The forward-collision warning's envelope (issue 12): over the grid of lead decelerations -3 to
// -9 m/s^2 (to rest), speeds 10 to 35 m/s and gaps of 1, 2 and 3 s headway + 15 m, the barrier
// alone (ACC authority -3.5 m/s^2) ends in a collision in some cases. In each of those the
// warning must come before the driver's last chance: the first cycle from which a driver braking
// at -8 m/s^2 after 1.5 s of reaction could no longer avoid it, found by simulating that
// driver from every cycle (point_mass_loop.h, not the warning's own formula). Cases without a
// collision should not warn. Measured figures: README.md "Forward-collision warning".
TEST(ForwardCollisionWarning, WarnsBeforeTheDriversLastChanceInEveryCollisionOfTheGrid) {
  int collisions = 0, safe = 0, safe_warned = 0;
  double worst_lead_s = 1e9;
  for (const Scenario& sc : envelopeGrid()) {
    const EnvelopeCase e = evaluateCase(sc);
    if (!e.collision) {
      ++safe;
      if (e.t_fcw_s) ++safe_warned;
      // a followable lead (-3 m/s^2 at our -3.5) is never a collision course
      if (sc.lead_decel == -3.0) EXPECT_FALSE(e.t_fcw_s) << sc.v0 << " " << sc.gap0;
      continue;
    }
    ++collisions;
    EXPECT_LT(sc.lead_decel, -3.5) << "the ACC can follow a lead braking less than its authority";
    ASSERT_TRUE(e.avoidable_at_onset) << sc.lead_decel << " " << sc.v0 << " " << sc.gap0;
    ASSERT_TRUE(e.t_fcw_s) << "no warning before the collision: " << sc.lead_decel << " " << sc.v0 << " " << sc.gap0;
    ASSERT_TRUE(e.lead_time_s);
    // the warning comes before the last chance, with a margin for a driver slower than 1.5 s
    EXPECT_GE(*e.lead_time_s, 0.5) << sc.lead_decel << " " << sc.v0 << " " << sc.gap0;
    EXPECT_GE(*e.t_fcw_s, sc.t_brake) << "a warning before the lead brakes";
    worst_lead_s = std::min(worst_lead_s, *e.lead_time_s);
  }
  std::printf("grid: %d collisions, worst lead time %.2f s; %d without collision, %d of them warned\n", collisions,
              worst_lead_s, safe, safe_warned);
  // the barrier at k = 0.1 does not brake early enough against hard braking (README.md)
  EXPECT_GE(collisions, 10);
  EXPECT_LE(safe_warned, safe / 20);  // few warnings without a collision: at most 5 %
}

// The driver's last chance (branchAvoids), checked by hand: the car at 20 m/s behind a stopped
// car. A driver reacting after 1.5 s travels at most 30 m in the reaction and then needs
// 20^2 / 16 = 25 m; with no reaction time the 25 m alone decide.
TEST(ForwardCollisionWarning, DriversLastChanceByHand) {
  Scenario sc;
  sc.v0 = 20.0;
  sc.lead_decel = 0.0;
  sc.t_brake = 0.0;
  sc.v_des = 20.0;
  SpeedController ctl;
  // from 10 m: 1.5 s at >= -3.5 m/s^2 from 20 m/s covers >= 26 m > 10 m
  Vehicles near{10.0, 20.0, 0.0};
  EXPECT_FALSE(branchAvoids(sc, ctl, near, 0, DriverModel{}));
  // from 200 m: even without any braking in the reaction, 30 m + 25 m < 200 m
  Vehicles far{200.0, 20.0, 0.0};
  EXPECT_TRUE(branchAvoids(sc, ctl, far, 0, DriverModel{}));
  // a driver braking at once (no reaction time): 25 m of braking suffice from 26 m, not from 24 m
  Vehicles mid{26.0, 20.0, 0.0};
  EXPECT_TRUE(branchAvoids(sc, ctl, mid, 0, DriverModel{0.0, -8.0}));
  Vehicles short_of{24.0, 20.0, 0.0};
  EXPECT_FALSE(branchAvoids(sc, ctl, short_of, 0, DriverModel{0.0, -8.0}));
}

// Cut-in close ahead (README.md "Cut-in"): the deployment cancelled the ACC (command below
// -2.5 m/s^2 and the lead 5 m closer within 2 s) and left the braking to the driver; here the
// barrier keeps braking with the full authority and the warning sounds. In every case of a
// grid of cut-ins the barrier-with-warning keeps at least the spacing of the cancel (the car
// brakes during the driver's reaction instead of coasting), and the warning fires at once.
TEST(CutIn, BrakingBarrierWithWarningKeepsMoreSpacingThanDisengaging) {
  const DriverModel driver;
  int cases = 0;
  for (double gap0 : {8.0, 12.0, 20.0}) {
    for (double closing : {3.0, 6.0, 10.0}) {
      const double v = 30.0, vl = v - closing;
      // (a) as deployed: cancel, the car coasts through the driver's reaction, then -8 m/s^2
      Vehicles a{gap0, v, vl};
      double min_a = a.s;
      for (double t = 0.0; t < driver.reaction_s; t += kDtS) a.advance(0.0, 0.0), min_a = std::min(min_a, a.s);
      while (a.v > 0.0 && a.v > a.vl) a.advance(driver.driver_mps2, 0.0), min_a = std::min(min_a, a.s);
      // (b) here: the barrier brakes (the controller in the loop, following at 30 m/s before), then -8
      SpeedController ctl;
      Vehicles b{200.0, v, v};
      for (int k = 0; k < 100; ++k) {  // 2 s of following with no lead close
        ctl.step(cycleInput(k * kDtS, b, v));
      }
      b = Vehicles{gap0, v, vl};
      double min_b = b.s;
      bool warned = false;
      std::string reason;
      int k = 100;
      for (; k < 100 + static_cast<int>(driver.reaction_s / kDtS); ++k) {
        const ControlOutput out = ctl.step(cycleInput(k * kDtS, b, v));
        if (out.fcw.fcw && !warned) warned = true, reason = out.fcw.reason;
        b.advance(out.u_mps2, 0.0);
        min_b = std::min(min_b, b.s);
      }
      while (b.v > 0.0 && b.v > b.vl) b.advance(driver.driver_mps2, 0.0), min_b = std::min(min_b, b.s);
      std::printf("cut-in at %.0f m closing %.0f m/s: min gap %.2f m disengaging, %.2f m braking + warning (%s)\n",
                  gap0, closing, min_a, min_b, reason.c_str());
      EXPECT_GT(min_b, min_a + 1.0) << gap0 << " " << closing;
      EXPECT_TRUE(warned) << gap0 << " " << closing;
      ++cases;
    }
  }
  EXPECT_EQ(cases, 9);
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
