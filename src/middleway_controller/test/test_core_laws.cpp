// Unit tests of every law of the controller at the paper's parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "middleway_controller/core/cbf_filter.h"
#include "middleway_controller/core/forward_collision_warning.h"
#include "middleway_controller/core/prevailing_speed_estimator.h"
#include "middleway_controller/core/speed_controller.h"
#include "middleway_controller/core/speed_ramp.h"
#include "middleway_controller/core/speed_selector.h"

using namespace middleway_controller;

namespace {
constexpr double kRadarPeriodS = 0.05;  // TSS2 radar cycle, 20 Hz

RadarTrackObservation track(std::uint8_t index, double rel_speed_mps, double long_dist_m = 50.0,
                            bool valid = true) {
  RadarTrackObservation t;
  t.index = index;
  t.valid_flag = valid;
  t.long_dist_m = long_dist_m;
  t.lat_dist_m = 3.5;
  t.rel_speed_mps = rel_speed_mps;
  t.score = std::numeric_limits<double>::quiet_NaN();
  return t;
}
}  // namespace

// ---------------------------------------------------------------- PrevailingSpeedEstimator
TEST(PrevailingSpeedEstimator, MeanOfAbsoluteSpeedsOfFasterTracksOnly) {
  PrevailingSpeedConfig cfg;
  cfg.min_observations = 1;
  PrevailingSpeedEstimator est(cfg);
  // ego 20 m/s: tracks at +4, +6 (faster) and -3, 0 (not faster)
  ASSERT_TRUE(est.addRadarCycle(10.0, 20.0, {track(0, 4.0), track(1, 6.0), track(2, -3.0), track(3, 0.0)}));
  PrevailingSpeedEstimate p = est.estimate(10.0);
  ASSERT_TRUE(p.v_pr_mps.has_value());
  EXPECT_DOUBLE_EQ(*p.v_pr_mps, 25.0);
  EXPECT_EQ(p.num_observations, 2u);
  EXPECT_EQ(p.num_distinct_tracks, 2u);
  // absolute speed uses the ego speed at each cycle's stamp
  ASSERT_TRUE(est.addRadarCycle(10.05, 10.0, {track(0, 4.0)}));
  p = est.estimate(10.05);
  EXPECT_DOUBLE_EQ(*p.v_pr_mps, (24.0 + 26.0 + 14.0) / 3.0);
}

TEST(PrevailingSpeedEstimator, DeploymentDefaultNeeds100DetectionsWhichIsOneTrackFor5s) {
  PrevailingSpeedEstimator est;  // defaults: 5 s window, 100 observations
  EXPECT_EQ(est.config().min_observations, 100u);
  EXPECT_DOUBLE_EQ(est.config().window_s, 5.0);
  double t = 100.0;
  for (int i = 0; i < 99; ++i, t += kRadarPeriodS) est.addRadarCycle(t, 20.0, {track(0, 5.0)});
  PrevailingSpeedEstimate p = est.estimate(t - kRadarPeriodS);
  EXPECT_FALSE(p.v_pr_mps.has_value());
  EXPECT_EQ(p.num_observations, 99u);
  est.addRadarCycle(t, 20.0, {track(0, 5.0)});
  p = est.estimate(t);
  ASSERT_TRUE(p.v_pr_mps.has_value());  // 100 cycles of one track = 4.95 s at 20 Hz
  EXPECT_DOUBLE_EQ(*p.v_pr_mps, 25.0);
}

TEST(PrevailingSpeedEstimator, WindowIsByMessageTime) {
  PrevailingSpeedConfig cfg;
  cfg.min_observations = 1;
  PrevailingSpeedEstimator est(cfg);
  est.addRadarCycle(0.0, 20.0, {track(0, 10.0)});  // 30 m/s
  est.addRadarCycle(3.0, 20.0, {track(0, 2.0)});   // 22 m/s
  EXPECT_DOUBLE_EQ(*est.estimate(4.9).v_pr_mps, 26.0);
  EXPECT_DOUBLE_EQ(*est.estimate(5.01).v_pr_mps, 22.0);  // the t=0 sample left the 5 s window
  EXPECT_FALSE(est.estimate(8.01).v_pr_mps.has_value());
  EXPECT_EQ(est.estimate(8.01).num_observations, 0u);
}

TEST(PrevailingSpeedEstimator, ValidityRuleFlagDistanceAndLateralRange) {
  PrevailingSpeedConfig cfg;
  cfg.min_observations = 1;
  cfg.validity.openpilot_score_hold = false;
  PrevailingSpeedEstimator est(cfg);
  auto lateral = track(4, 5.0);
  lateral.lat_dist_m = -20.0;
  est.addRadarCycle(1.0, 20.0,
                    {track(0, 5.0, 50.0, false),  // VALID flag clear
                     track(1, 5.0, 0.5),          // too close
                     track(2, 5.0, 255.0),        // the radar's no-target distance
                     track(3, 5.0, 210.0),        // beyond max_long_dist_m
                     lateral});
  EXPECT_EQ(est.estimate(1.0).num_observations, 0u);
  est.addRadarCycle(1.05, 20.0, {track(5, 5.0, 199.0)});
  EXPECT_EQ(est.estimate(1.05).num_observations, 1u);
}

TEST(PrevailingSpeedEstimator, OpenpilotScoreHoldKeepsATrackWhoseValidBitDropsOut) {
  PrevailingSpeedConfig cfg;
  cfg.min_observations = 1;
  PrevailingSpeedEstimator est(cfg);
  est.addRadarCycle(1.0, 20.0, {track(0, 5.0)});   // valid: counter 1
  est.addRadarCycle(1.05, 20.0, {track(0, 5.0)});  // valid: counter 2
  auto dropped = track(0, 5.0, 50.0, false);
  dropped.score = 60.0;
  est.addRadarCycle(1.10, 20.0, {dropped});  // VALID 0: counter 1 > 0 and SCORE > 50: held
  EXPECT_EQ(est.estimate(1.10).num_observations, 3u);
  // the counter decays: at 0 the track no longer counts
  est.addRadarCycle(1.15, 20.0, {dropped});
  EXPECT_EQ(est.estimate(1.15).num_observations, 3u);
  // a NEW_TRACK resets the counter, so a fresh track with VALID 0 is not held
  est.addRadarCycle(1.20, 20.0, {track(1, 5.0)});
  est.addRadarCycle(1.25, 20.0, {track(1, 5.0)});
  auto fresh = track(1, 5.0, 50.0, false);
  fresh.new_track = true;
  fresh.score = 90.0;
  est.addRadarCycle(1.30, 20.0, {fresh});
  EXPECT_EQ(est.estimate(1.30).num_observations, 5u);
  // and a low score never holds
  est.addRadarCycle(1.35, 20.0, {track(2, 5.0)});
  est.addRadarCycle(1.40, 20.0, {track(2, 5.0)});
  auto low = track(2, 5.0, 50.0, false);
  low.score = 40.0;
  est.addRadarCycle(1.45, 20.0, {low});
  EXPECT_EQ(est.estimate(1.45).num_observations, 7u);
}

TEST(PrevailingSpeedEstimator, NonFiniteInputsAreRejectedAndCounted) {
  PrevailingSpeedConfig cfg;
  cfg.min_observations = 1;
  PrevailingSpeedEstimator est(cfg);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(est.addRadarCycle(nan, 20.0, {track(0, 5.0)}));
  EXPECT_FALSE(est.addRadarCycle(1.0, std::numeric_limits<double>::infinity(), {track(0, 5.0)}));
  EXPECT_TRUE(est.addRadarCycle(1.0, 20.0, {track(0, nan), track(1, 5.0)}));
  EXPECT_EQ(est.rejectedNonFinite(), 3u);
  EXPECT_EQ(est.estimate(1.0).num_observations, 1u);
  EXPECT_DOUBLE_EQ(*est.estimate(1.0).v_pr_mps, 25.0);
}

TEST(PrevailingSpeedEstimator, MinDistinctTracksCountsVehiclesNotDetections) {
  PrevailingSpeedConfig cfg;
  cfg.min_observations = 10;
  cfg.min_distinct_tracks = 2;
  PrevailingSpeedEstimator est(cfg);
  for (int i = 0; i < 20; ++i) est.addRadarCycle(i * kRadarPeriodS, 20.0, {track(0, 5.0)});
  EXPECT_FALSE(est.estimate(19 * kRadarPeriodS).v_pr_mps.has_value());
  est.addRadarCycle(1.0, 20.0, {track(7, 9.0)});
  EXPECT_TRUE(est.estimate(1.0).v_pr_mps.has_value());
}

TEST(PrevailingSpeedEstimator, TimeGoingBackClearsTheWindow) {
  PrevailingSpeedConfig cfg;
  cfg.min_observations = 1;
  PrevailingSpeedEstimator est(cfg);
  est.addRadarCycle(50.0, 20.0, {track(0, 10.0)});
  est.addRadarCycle(10.0, 20.0, {track(0, 2.0)});  // bag restarted
  EXPECT_DOUBLE_EQ(*est.estimate(10.0).v_pr_mps, 22.0);
  EXPECT_EQ(est.estimate(10.0).num_observations, 1u);
}

TEST(EgoSpeedHistory, EgoSpeedAtTheRadarStamp) {
  EgoSpeedHistory h;
  EXPECT_FALSE(h.at(1.0, 0.5).has_value());
  h.add(1.00, 20.0);
  h.add(1.02, 21.0);
  EXPECT_DOUBLE_EQ(*h.at(1.01, 0.5), 20.5);   // interpolated between the samples around it
  EXPECT_DOUBLE_EQ(*h.at(1.02, 0.5), 21.0);
  EXPECT_DOUBLE_EQ(*h.at(1.30, 0.5), 21.0);   // after the newest: the newest, within the gap
  EXPECT_FALSE(h.at(1.60, 0.5).has_value());  // too far from any sample
  EXPECT_DOUBLE_EQ(*h.at(0.90, 0.5), 20.0);   // before the oldest: the oldest
  EXPECT_FALSE(h.add(1.04, std::numeric_limits<double>::quiet_NaN()));
  h.add(5.00, 30.0);                          // a 4 s hole: no interpolation across it
  EXPECT_DOUBLE_EQ(*h.at(1.10, 0.5), 21.0);
  EXPECT_FALSE(h.at(3.00, 0.5).has_value());
  h.add(2.0, 10.0);                           // time went back: history restarts
  EXPECT_DOUBLE_EQ(*h.at(2.1, 0.5), 10.0);
}

// ---------------------------------------------------------------- SpeedSelector
namespace {
SpeedSelectorInput engagedInput(double v_pr, double v_vsl, DriveMode mode = DriveMode::kSport,
                                double v_set = 33.0) {
  SpeedSelectorInput in;
  in.engaged = true;
  in.v_ego_mps = 24.0;
  in.v_set_mps = v_set;
  in.drive_mode = mode;
  in.v_vsl_mps = v_vsl;
  in.v_pr_mps = v_pr;
  return in;
}
}  // namespace

TEST(SpeedSelector, OffsetsFromDriveMode) {
  SpeedSelector sel;
  EXPECT_DOUBLE_EQ(sel.offsetFor(DriveMode::kSport), 2.0);
  EXPECT_DOUBLE_EQ(sel.offsetFor(DriveMode::kNormal), 4.0);
  EXPECT_DOUBLE_EQ(sel.offsetFor(DriveMode::kEco), 6.0);
}

TEST(SpeedSelector, PrevailingSpeedAtOrBelowTheLimitGivesTheLimit) {
  SpeedSelector sel;
  for (double v_pr : {10.0, 20.0, 24.0}) {  // 24 - 2 = 22 = limit: the boundary is VSL
    SpeedSelection s = sel.select(engagedInput(v_pr, 22.0));
    EXPECT_DOUBLE_EQ(s.v_des_mps, 22.0) << v_pr;
    EXPECT_EQ(s.mode, Mode::kVsl) << v_pr;
  }
  // v_pr none (published as 0) with a valid VSL: the limit
  SpeedSelectorInput in = engagedInput(0.0, 22.0);
  in.v_pr_mps.reset();
  EXPECT_DOUBLE_EQ(sel.select(in).v_des_mps, 22.0);
  EXPECT_EQ(sel.select(in).mode, Mode::kVsl);
}

TEST(SpeedSelector, SportOffsetTracksPrevailingSpeedMinus2AboveTheLimit) {
  SpeedSelector sel;
  for (double v_pr : {24.01, 26.0, 30.0}) {
    SpeedSelection s = sel.select(engagedInput(v_pr, 22.0));
    EXPECT_NEAR(s.v_des_mps, v_pr - 2.0, 1e-12);
    EXPECT_EQ(s.mode, Mode::kMiddleway);
  }
  EXPECT_NEAR(sel.select(engagedInput(30.0, 22.0, DriveMode::kNormal)).v_des_mps, 26.0, 1e-12);
  EXPECT_NEAR(sel.select(engagedInput(30.0, 22.0, DriveMode::kEco)).v_des_mps, 24.0, 1e-12);
  EXPECT_EQ(sel.select(engagedInput(28.0, 22.0, DriveMode::kEco)).mode, Mode::kVsl);  // 22 = limit
}

TEST(SpeedSelector, NeverAboveTheDriversSetSpeedNorTheAbsoluteCap) {
  SpeedSelector sel;
  SpeedSelection s = sel.select(engagedInput(40.0, 22.0, DriveMode::kSport, 27.0));
  EXPECT_DOUBLE_EQ(s.v_mid_mps, 27.0);
  EXPECT_DOUBLE_EQ(s.v_des_mps, 27.0);
  // set speed below the posted limit: the driver's speed wins
  EXPECT_DOUBLE_EQ(sel.select(engagedInput(20.0, 29.0, DriveMode::kSport, 25.0)).v_des_mps, 25.0);
  // absolute cap, 32 m/s, in both Middleway and Normal
  EXPECT_DOUBLE_EQ(sel.select(engagedInput(45.0, 22.0, DriveMode::kSport, 40.0)).v_des_mps, 32.0);
  SpeedSelectorInput normal = engagedInput(0.0, 0.0, DriveMode::kSport, 40.0);
  normal.v_vsl_mps.reset();
  EXPECT_DOUBLE_EQ(sel.select(normal).v_des_mps, 32.0);
}

TEST(SpeedSelector, MultiplexerDisengagedAndNormal) {
  SpeedSelector sel;
  SpeedSelectorInput in = engagedInput(30.0, 22.0);
  in.engaged = false;
  SpeedSelection s = sel.select(in);
  EXPECT_EQ(s.mode, Mode::kDisengaged);
  EXPECT_DOUBLE_EQ(s.v_des_mps, in.v_ego_mps);
  in.engaged = true;
  in.v_vsl_mps.reset();  // outside the corridor / invalid / stale VSL
  in.v_set_mps = 30.0;
  s = sel.select(in);
  EXPECT_EQ(s.mode, Mode::kNormal);
  EXPECT_DOUBLE_EQ(s.v_des_mps, 30.0);
  EXPECT_TRUE(std::isnan(s.v_mid_mps));
}

// ---------------------------------------------------------------- SpeedRamp
TEST(SpeedRamp, RisesAt1p5AndFallsAt2p0MetresPerSecondSquared) {
  SpeedRamp ramp;
  double t = 0.0;
  ramp.update(t, 30.0, 20.0, true);  // engagement: starts at the current speed
  EXPECT_DOUBLE_EQ(*ramp.value(), 20.0);
  for (int i = 0; i < 20; ++i) ramp.update(t += 0.05, 30.0, 20.0, true);
  EXPECT_NEAR(*ramp.value(), 21.5, 1e-9);  // +1.5 m/s after 1 s
  for (int i = 0; i < 10; ++i) ramp.update(t += 0.1, 10.0, 20.0, true);  // 10 Hz as deployed
  EXPECT_NEAR(*ramp.value(), 19.5, 1e-9);  // -2.0 m/s after 1 s
  for (int i = 0; i < 200; ++i) ramp.update(t += 0.05, 18.0, 20.0, true);
  EXPECT_DOUBLE_EQ(*ramp.value(), 18.0);  // settles on the target, no overshoot
}

TEST(SpeedRamp, RestartsFromTheCurrentSpeedOnEngagement) {
  SpeedRamp ramp;
  ramp.update(0.0, 30.0, 20.0, true);
  ramp.update(0.5, 30.0, 20.0, true);
  EXPECT_NEAR(*ramp.value(), 20.75, 1e-9);
  ramp.update(0.55, 30.0, 17.0, false);  // disengaged: follows the current speed
  EXPECT_DOUBLE_EQ(*ramp.value(), 17.0);
  ramp.update(0.60, 30.0, 16.0, true);  // re-engaged: from the current speed again
  EXPECT_DOUBLE_EQ(*ramp.value(), 16.0);
  ramp.update(5.0, 30.0, 15.0, true);  // a 4.4 s gap restarts too
  EXPECT_DOUBLE_EQ(*ramp.value(), 15.0);
}

// ---------------------------------------------------------------- nominal P and CBF
TEST(NominalControl, ProportionalWithKp0p8) {
  SpeedControllerConfig cfg;
  EXPECT_DOUBLE_EQ(cfg.kp, 0.8);
  EXPECT_DOUBLE_EQ(nominalAccel(cfg.kp, 25.0, 24.0), 0.8);
  EXPECT_DOUBLE_EQ(nominalAccel(cfg.kp, 20.0, 22.5), -2.0);
}

TEST(CbfFilter, TimeGapBarrierAtThePapersParameters) {
  CbfFilter cbf;
  EXPECT_DOUBLE_EQ(cbf.config().k, 0.1);
  EXPECT_DOUBLE_EQ(cbf.config().t_min_s, 2.0);
  EXPECT_DOUBLE_EQ(cbf.config().s_min_m, 15.0);
  // s = 50, v = 20, v_l = 18: 0.05 (50 - 55) + (-2)/2 = -1.25
  EXPECT_NEAR(cbf.timeGapBound(50.0, 20.0, 18.0), -1.25, 1e-12);
  // on the boundary of the safe set at equal speeds: zero
  EXPECT_NEAR(cbf.timeGapBound(55.0, 20.0, 20.0), 0.0, 1e-12);
  // the deployment's collision barrier: (0.5 + 0.5)(-2) + 0.25 (50 - 15) = 6.75
  EXPECT_NEAR(cbf.collisionBound(50.0, 20.0, 18.0), 6.75, 1e-12);
}

TEST(CbfFilter, NoLeadMeansNoConstraint) {
  CbfFilter cbf;
  LeadMeasurement none;
  none.present = false;
  none.t_s = 10.0;
  CbfResult r = cbf.evaluate(10.02, 25.0, none);
  EXPECT_TRUE(std::isinf(r.u_safe_mps2) && r.u_safe_mps2 > 0);
  EXPECT_FALSE(r.lead_used);
}

TEST(CbfFilter, BothBarriersAndTheMinimum) {
  CbfFilter cbf;
  LeadMeasurement lead{true, 20.0, -10.0, 5.0};  // a close cut-in closing at 10 m/s
  CbfResult r = cbf.evaluate(5.0, 25.0, lead);
  EXPECT_NEAR(r.u_tg_mps2, 0.05 * (20.0 - 65.0) - 5.0, 1e-12);        // -7.25
  EXPECT_NEAR(r.u_ca_mps2, 1.0 * -10.0 + 0.25 * (20.0 - 15.0), 1e-12);  // -8.75
  EXPECT_DOUBLE_EQ(r.u_safe_mps2, r.u_ca_mps2);  // here the collision barrier binds
  CbfConfig cfg;
  cfg.collision_barrier = false;
  EXPECT_DOUBLE_EQ(CbfFilter(cfg).evaluate(5.0, 25.0, lead).u_safe_mps2, r.u_tg_mps2);
}

TEST(CbfFilter, StaleLeadIsPropagatedWithWorstCaseBrakingAndForbidsAcceleration) {
  CbfFilter cbf;
  LeadMeasurement lead{true, 80.0, 0.0, 10.0};  // 80 m, same speed: u_tg = 0.05*(80-55) = 1.25
  CbfResult fresh = cbf.evaluate(10.3, 20.0, lead);
  EXPECT_FALSE(fresh.lead_stale);
  EXPECT_NEAR(fresh.u_safe_mps2, 1.25, 1e-12);
  CbfResult stale = cbf.evaluate(11.0, 20.0, lead);  // 1 s old
  EXPECT_TRUE(stale.lead_stale);
  // lead assumed to brake at 3.5 m/s^2 for 1 s: v_l 16.5, travelled 18.25 m; ego 20 m
  EXPECT_NEAR(stale.gap_m, 78.25, 1e-9);
  EXPECT_NEAR(stale.v_lead_mps, 16.5, 1e-9);
  EXPECT_NEAR(stale.u_tg_mps2, 0.05 * (78.25 - 55.0) + (16.5 - 20.0) / 2.0, 1e-9);
  EXPECT_LE(stale.u_safe_mps2, 0.0);
  // stale "no lead" and never any lead message: no acceleration, braking not forced
  LeadMeasurement none{false, 0.0, 0.0, 10.0};
  EXPECT_DOUBLE_EQ(cbf.evaluate(11.0, 20.0, none).u_safe_mps2, 0.0);
  EXPECT_DOUBLE_EQ(cbf.evaluate(11.0, 20.0, std::nullopt).u_safe_mps2, 0.0);
}

TEST(AccelLimiter, ClampsToTheVehiclesRangeAndLimitsJerk) {
  AccelLimitConfig cfg;
  cfg.jerk_limit_mps3 = 0.0;
  AccelLimiter off(cfg);
  EXPECT_DOUBLE_EQ(off.apply(0.0, 5.0, false), 2.0);
  EXPECT_DOUBLE_EQ(off.apply(0.02, -9.0, false), -3.5);
  AccelLimiter jerk;  // 5 m/s^3
  jerk.reset(0.0);
  EXPECT_DOUBLE_EQ(jerk.apply(0.0, 2.0, false), 0.0);
  EXPECT_NEAR(jerk.apply(0.1, 2.0, false), 0.5, 1e-12);
  EXPECT_NEAR(jerk.apply(0.2, -3.0, false), 0.0, 1e-12);
  // the barrier may brake faster than the jerk limit, within the clamp
  EXPECT_DOUBLE_EQ(jerk.apply(0.3, -6.0, true), -3.5);
  // a gap restarts the limiter at the request
  EXPECT_DOUBLE_EQ(jerk.apply(5.0, 1.0, false), 1.0);
}

// ---------------------------------------------------------------- modes through one cycle
TEST(SpeedController, ModeIsCbfExactlyWhenTheBarrierIsBelowTheNominal) {
  SpeedControllerConfig cfg;
  cfg.limits.jerk_limit_mps3 = 0.0;
  SpeedController ctl(cfg);
  ControlInput in;
  in.t_s = 1.0;
  in.engaged = true;
  in.v_ego_mps = 20.0;
  in.v_des_mps = 22.0;
  in.selector_mode = Mode::kVsl;
  ctl.step(in);  // engagement: ramp at 20
  in.t_s = 1.05;
  // ramp 20.075, u_nom = 0.06; lead at exactly the barrier's boundary with equal speed: u_safe 0
  in.lead = LeadMeasurement{true, 55.0, 0.0, 1.05};
  ControlOutput out = ctl.step(in);
  EXPECT_NEAR(out.u_nom_mps2, 0.8 * 0.075, 1e-9);
  EXPECT_NEAR(out.cbf.u_safe_mps2, 0.0, 1e-12);
  EXPECT_EQ(out.mode, Mode::kCbf);
  EXPECT_NEAR(out.u_mps2, 0.0, 1e-12);
  // a lead far enough ahead: the selector's mode stands
  in.t_s = 1.10;
  in.lead = LeadMeasurement{true, 120.0, 0.0, 1.10};
  out = ctl.step(in);
  EXPECT_EQ(out.mode, Mode::kVsl);
  EXPECT_NEAR(out.u_mps2, out.u_nom_mps2, 1e-12);
  // disengaged stays Disengaged whatever the barrier says
  in.engaged = false;
  in.selector_mode = Mode::kDisengaged;
  in.lead = LeadMeasurement{true, 20.0, -5.0, 1.15};
  in.t_s = 1.15;
  EXPECT_EQ(ctl.step(in).mode, Mode::kDisengaged);
}

TEST(SpeedController, ModeAtEachBoundary) {
  SpeedSelector sel;
  // VSL | Middleway at v_pr - v_offset = v_vsl (normal offset 4)
  EXPECT_EQ(sel.select(engagedInput(26.0, 22.0, DriveMode::kNormal)).mode, Mode::kVsl);
  EXPECT_EQ(sel.select(engagedInput(26.0 + 1e-9, 22.0, DriveMode::kNormal)).mode, Mode::kMiddleway);
  // Normal | VSL: whether a valid VSL exists
  SpeedSelectorInput no_vsl = engagedInput(26.0, 22.0);
  no_vsl.v_vsl_mps.reset();
  EXPECT_EQ(sel.select(no_vsl).mode, Mode::kNormal);
  // Disengaged | engaged
  no_vsl.engaged = false;
  EXPECT_EQ(sel.select(no_vsl).mode, Mode::kDisengaged);
  // CBF at u_safe = u_nom: not yet (strictly below overrides). At engagement v_ramp = v, so
  // u_nom = 0, and a lead on the safe set's boundary at equal speed gives u_safe = 0.
  SpeedControllerConfig cfg;
  cfg.cbf.collision_barrier = false;
  SpeedController ctl(cfg);
  ControlInput in;
  in.t_s = 3.0;
  in.engaged = true;
  in.v_ego_mps = 20.0;
  in.v_des_mps = 25.0;
  in.selector_mode = Mode::kVsl;
  in.lead = LeadMeasurement{true, 55.0, 0.0, 3.0};
  ControlOutput out = ctl.step(in);
  EXPECT_DOUBLE_EQ(out.u_nom_mps2, 0.0);
  EXPECT_DOUBLE_EQ(out.cbf.u_safe_mps2, 0.0);
  EXPECT_EQ(out.mode, Mode::kVsl);
  in.lead = LeadMeasurement{true, 55.0 - 1e-6, 0.0, 3.0};
  ctl.reset();
  EXPECT_EQ(ctl.step(in).mode, Mode::kCbf);
}

// ---------------------------------------------------------------- nominal clamp, hold back, low speed
TEST(SpeedController, NominalClampIsTheDeploymentsWhileTheBarrierHasTheFullAuthority) {
  SpeedControllerConfig cfg;
  EXPECT_DOUBLE_EQ(cfg.nominal_accel_min_mps2, -3.0);
  EXPECT_DOUBLE_EQ(cfg.nominal_accel_max_mps2, 1.5);
  EXPECT_DOUBLE_EQ(cfg.limits.accel_min_mps2, -3.5);
  cfg.limits.jerk_limit_mps3 = 0.0;
  cfg.ramp.rate_up_mps2 = cfg.ramp.rate_down_mps2 = 5.0;
  SpeedController ctl(cfg);
  ControlInput in;
  in.engaged = true;
  in.v_ego_mps = 20.0;
  in.v_des_mps = 30.0;
  in.selector_mode = Mode::kVsl;
  in.lead = LeadMeasurement{true, 250.0, 0.0, 0.0};
  ctl.step(in);
  in.t_s = in.lead->t_s = 1.0;  // ramp 25: 0.8 * 5 = 4 -> 1.5
  ControlOutput out = ctl.step(in);
  EXPECT_DOUBLE_EQ(out.u_nom_mps2, 1.5);
  EXPECT_DOUBLE_EQ(out.u_mps2, 1.5);
  in.v_des_mps = 10.0;
  in.t_s = in.lead->t_s = 2.0;  // ramp 20 then down to 20 - 5 = 15: 0.8 * -5 = -4 -> -3.0
  ctl.step(in);
  in.t_s = in.lead->t_s = 3.0;
  out = ctl.step(in);
  EXPECT_DOUBLE_EQ(out.u_nom_mps2, -3.0);
  EXPECT_DOUBLE_EQ(out.u_mps2, -3.0);
  // the barrier may ask for more: a close, slower lead gets -3.5 (the car's limit)
  in.lead = LeadMeasurement{true, 20.0, -8.0, 3.02};
  in.t_s = 3.02;
  out = ctl.step(in);
  EXPECT_LT(out.cbf.u_safe_mps2, -3.5);
  EXPECT_DOUBLE_EQ(out.u_mps2, -3.5);
  EXPECT_EQ(out.mode, Mode::kCbf);
}

TEST(SpeedController, HoldBackIsItsOwnStateNotTheBarrier) {
  SpeedController ctl;
  ControlInput in;
  in.t_s = 10.0;
  in.engaged = true;
  in.v_ego_mps = 20.0;
  in.v_des_mps = 25.0;
  in.selector_mode = Mode::kNormal;
  ctl.step(in);  // engagement, ramp at 20
  in.t_s = 10.5;  // u_nom = 0.8 * 0.75 > 0, no lead message ever
  ControlOutput out = ctl.step(in);
  EXPECT_GT(out.u_nom_mps2, 0.0);
  EXPECT_TRUE(out.cbf.hold_back);
  EXPECT_EQ(out.cbf.hold_back_reason, "no lead message received");
  EXPECT_DOUBLE_EQ(out.cbf.u_safe_mps2, 0.0);
  EXPECT_TRUE(std::isinf(out.cbf.u_barrier_mps2));
  EXPECT_LE(out.u_mps2, 0.0);
  EXPECT_EQ(out.mode, Mode::kNormal);  // not CBF: no lead is constraining us
  // a stale "no lead" (0.8 s old, max 0.5 s)
  in.lead = LeadMeasurement{false, 0.0, 0.0, 9.8};
  in.t_s = 10.6;
  out = ctl.step(in);
  EXPECT_TRUE(out.cbf.hold_back);
  EXPECT_EQ(out.cbf.hold_back_reason, "lead information 0.80 s old (max 0.50 s)");
  EXPECT_EQ(out.mode, Mode::kNormal);
  // a fresh "no lead": no hold back, the nominal command
  in.lead = LeadMeasurement{false, 0.0, 0.0, 10.62};
  in.t_s = 10.62;
  out = ctl.step(in);
  EXPECT_FALSE(out.cbf.hold_back);
  EXPECT_TRUE(out.cbf.hold_back_reason.empty());
  // a stale lead whose propagated barrier binds below the nominal: that is CBF (a lead acts)
  in.lead = LeadMeasurement{true, 30.0, -2.0, 10.0};
  in.t_s = 10.64;
  out = ctl.step(in);
  EXPECT_TRUE(out.cbf.hold_back);
  EXPECT_LT(out.cbf.u_barrier_mps2, out.u_nom_mps2);
  EXPECT_EQ(out.mode, Mode::kCbf);
}

TEST(SpeedController, HoldsTheBrakeAtAStopAndDoesNotBrakeWhenStartingOff) {
  SpeedControllerConfig cfg;
  SpeedController ctl(cfg);
  ControlInput in;
  in.engaged = true;
  in.v_ego_mps = 0.0;
  in.v_des_mps = 0.0;
  in.selector_mode = Mode::kVsl;
  double t = 0.0;
  ControlOutput out;
  for (int k = 0; k < 50; ++k, t += 0.02) {  // 1 s stopped, nothing asks to move
    in.t_s = t;
    in.lead = LeadMeasurement{true, 20.0, 0.0, t};  // a stopped car 20 m ahead (beyond s_min)
    out = ctl.step(in);
  }
  EXPECT_TRUE(out.standstill_hold);
  EXPECT_DOUBLE_EQ(out.u_mps2, -1.0);  // the holding brake
  // the car ahead leaves: the setpoint rises; the first command is not braking
  in.v_des_mps = 10.0;
  bool first = true;
  for (int k = 0; k < 100; ++k, t += 0.02) {
    in.t_s = t;
    in.lead = LeadMeasurement{true, 60.0 + k * 0.2, 0.0, t};
    out = ctl.step(in);
    EXPECT_GE(out.u_mps2, 0.0) << k;  // never a braking command while starting off
    if (first) {
      EXPECT_TRUE(out.starting_off);
      EXPECT_FALSE(out.standstill_hold);
      first = false;
    }
    in.v_ego_mps += out.u_mps2 * 0.02;
  }
  // while starting off (below 3 m/s) a negative nominal is cut to 0, the barrier still brakes
  SpeedController c2(cfg);
  in.v_ego_mps = 0.0;
  in.v_des_mps = 5.0;
  in.t_s = 100.0;
  in.lead = LeadMeasurement{true, 80.0, 0.0, 100.0};
  c2.step(in);  // engagement at a stop: the ramp starts at 0, u_nom = 0: hold
  in.t_s = 100.02;
  in.lead->t_s = 100.02;
  EXPECT_TRUE(c2.step(in).starting_off);  // the ramp rose: asked to move
  in.v_ego_mps = 2.0;
  in.v_des_mps = 1.0;  // nominal negative
  in.t_s = 100.04;
  in.lead->t_s = 100.04;
  out = c2.step(in);
  EXPECT_TRUE(out.starting_off);
  EXPECT_LT(out.u_nom_mps2, 0.0);
  EXPECT_DOUBLE_EQ(out.u_mps2, 0.0);
  in.lead = LeadMeasurement{true, 10.0, -2.0, 100.06};  // a close, slower car: the barrier brakes
  in.t_s = 100.06;
  out = c2.step(in);
  EXPECT_LT(out.u_mps2, 0.0);
}

// ---------------------------------------------------------------- forward-collision warning
TEST(ForwardCollisionWarning, TimeToContactByHand) {
  // 20 m behind a car 10 m/s slower, no braking: 2 s
  EXPECT_NEAR(*timeToContact(20.0, 20.0, 0.0, 10.0, 0.0), 2.0, 1e-12);
  // 30 m/s braking at -3.5 towards a stopped car 100 m ahead: 100 = 30 t - 1.75 t^2
  EXPECT_NEAR(*timeToContact(100.0, 30.0, -3.5, 0.0, 0.0), (30.0 - std::sqrt(200.0)) / 3.5, 1e-9);
  // ... 130 m ahead: the car stops in 128.57 m, no contact
  EXPECT_FALSE(timeToContact(130.0, 30.0, -3.5, 0.0, 0.0).has_value());
  // both at 30 m/s, 75 m apart, lead braking at -6 to rest (75 m), ego at -3.5 (128.6 m): no
  // contact; at -9 the lead stops in 50 m after 3.33 s, and the ego's 128.6 m exceed 125 m:
  // contact after the lead stopped: 125 = 30 t - 1.75 t^2
  EXPECT_FALSE(timeToContact(75.0, 30.0, -3.5, 30.0, -6.0).has_value());
  EXPECT_NEAR(*timeToContact(75.0, 30.0, -3.5, 30.0, -9.0), (30.0 - std::sqrt(900.0 - 875.0)) / 3.5, 1e-9);
  EXPECT_DOUBLE_EQ(*timeToContact(0.0, 10.0, 0.0, 10.0, 0.0), 0.0);
}

TEST(ForwardCollisionWarning, WarnsOnACollisionCourseHoldsAndClears) {
  ForwardCollisionWarning fcw;
  FcwInput in;
  in.engaged = true;
  in.lead_fresh = true;
  in.v_ego_mps = 30.0;
  in.u_barrier_mps2 = -1.0;
  // a lead braking at -9 m/s^2 from 30 m/s, 75 m ahead: contact in 4.2 s even at -3.5
  double vl = 30.0, gap = 75.0;
  FcwOutput out;
  for (int k = 0; k <= 25; ++k) {
    in.t_s = k * 0.02;
    in.gap_m = gap;
    in.v_lead_mps = vl;
    out = fcw.update(in);
    gap += (vl - 30.0) * 0.02;
    vl -= 9.0 * 0.02;
  }
  EXPECT_NEAR(out.lead_accel_mps2, -9.0, 1e-6);
  EXPECT_TRUE(out.fcw);
  EXPECT_NE(out.reason.find("collision in"), std::string::npos) << out.reason;
  EXPECT_EQ(fcw.warnings(), 1u);
  // the lead stops braking and drives away: the warning holds 2 s, then clears
  const double t_end = in.t_s;
  for (int k = 1; k <= 150; ++k) {
    in.t_s = t_end + k * 0.02;
    in.gap_m = 200.0;
    in.v_lead_mps = 35.0;
    out = fcw.update(in);
    if (in.t_s - t_end < 1.9) EXPECT_TRUE(out.fcw) << in.t_s;
  }
  EXPECT_FALSE(out.fcw);
  EXPECT_TRUE(out.reason.empty());
  EXPECT_EQ(fcw.warnings(), 1u);
  // disengaged: the driver is driving, no take-over request
  in.engaged = false;
  in.gap_m = 5.0;
  in.v_lead_mps = 0.0;
  EXPECT_FALSE(fcw.update(in).fcw);
}

TEST(ForwardCollisionWarning, CutInCloseAheadWithHardBrakingWarns) {
  ForwardCollisionWarning fcw;
  FcwInput in;
  in.engaged = true;
  in.lead_fresh = true;
  in.v_ego_mps = 25.0;
  in.v_lead_mps = 25.0;
  in.gap_m = 60.0;
  in.u_barrier_mps2 = 0.0;
  for (int k = 0; k < 50; ++k) {
    in.t_s = k * 0.02;
    EXPECT_FALSE(fcw.update(in).fcw);
  }
  // a car 3 m/s slower cuts in at 15 m: the gap drops by 45 m at once, the barrier asks -3
  in.t_s = 1.0;
  in.gap_m = 15.0;
  in.v_lead_mps = 22.0;
  in.u_barrier_mps2 = -3.0;
  FcwOutput out = fcw.update(in);
  EXPECT_TRUE(out.fcw);
  EXPECT_NE(out.reason.find("cut-in"), std::string::npos) << out.reason;
  // the same jump with a mild barrier demand (-1 m/s^2, above -2.5) is no cut-in warning
  ForwardCollisionWarning calm;
  in.u_barrier_mps2 = 0.0;
  in.gap_m = 60.0;
  in.v_lead_mps = 25.0;
  for (int k = 0; k < 50; ++k) {
    in.t_s = k * 0.02;
    calm.update(in);
  }
  in.t_s = 1.0;
  in.gap_m = 40.0;
  in.v_lead_mps = 25.0;
  in.u_barrier_mps2 = -1.0;
  EXPECT_FALSE(calm.update(in).fcw);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
