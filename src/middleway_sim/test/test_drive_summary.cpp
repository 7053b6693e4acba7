// DriveSummary against hand calculations of its definitions (drive_summary.h), with the paper
// rule's tolerance from the message, as the simulator node passes it.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include <middleway_controller/MiddlewayState.h>

#include "middleway_sim/core/drive_summary.h"
#include "middleway_sim/core/units.h"

using middleway_sim::ControllerSample;
using middleway_sim::DriveSummary;
using State = middleway_controller::MiddlewayState;

namespace {

ControllerSample sample(double t, int mode, double v, double v_vsl, bool hold_back = false) {
  ControllerSample c;
  c.t_s = t;
  c.engaged = true;
  c.mode = mode;
  c.v_ego_mps = v;
  c.v_pr_valid = true;
  c.v_pr_mps = 26.0;
  c.vsl_valid = std::isfinite(v_vsl);
  c.v_vsl_mps = v_vsl;
  c.hold_back = hold_back;
  return c;
}

}  // namespace

TEST(DriveSummary, SharesHeadwaysAndDeficitsFollowTheirDefinitions) {
  DriveSummary s(State::PAPER_RULE_TOLERANCE_MPS);
  // 10 s engaged at 20 m/s, gap 30 m, posted 50 mph (22.35 m/s: compliant).
  // Acceleration ramps at 0.2 m/s^3 from -1 to +1 m/s^2.
  for (int i = 0; i < 1000; ++i) s.add_truth(i * 0.01, 0.01, true, 20.0, -1.0 + 0.2 * i * 0.01, true, 30.0, false, 50.0);
  // Controller at 10 Hz: 6 s CBF, 4 s VSL; v_pr 26 m/s valid (6 m/s deficit, > 10 mph = 4.47).
  for (int i = 0; i <= 100; ++i) s.add_controller(sample(i * 0.1, i < 60 ? 4 : 2, 20.0, 22.352));
  const auto j = s.to_json();
  EXPECT_NEAR(j["mode_share"]["cbf"].get<double>(), 0.6, 1e-6);
  EXPECT_NEAR(j["mode_share"]["vsl"].get<double>(), 0.4, 1e-6);
  EXPECT_EQ(j["mode_share"]["middleway"].get<double>(), 0.0);
  EXPECT_EQ(j["mode_share"]["hold_back"].get<double>(), 0.0);
  EXPECT_NEAR(j["min_time_headway_s"].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(j["min_gap_m"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(j["accel_max_mps2"].get<double>(), 0.998, 1e-9);
  EXPECT_NEAR(j["accel_min_mps2"].get<double>(), -1.0, 1e-9);
  EXPECT_NEAR(j["jerk_p99_mps3"].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(j["prevailing_deficit_mean_mps"].get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(j["prevailing_deficit_p95_mps"].get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(j["time_10mph_below_prevailing_s"].get<double>(), 10.0, 1e-6);
  EXPECT_NEAR(j["vsl_compliance_share"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["engaged_s"].get<double>(), 10.0, 1e-6);
  EXPECT_NEAR(j["duration_s"].get<double>(), 10.0, 1e-6);
  // 20 m/s against 22.35 m/s posted, 2.35 m/s below (more than 1 mph): all CBF-Mode by the paper's rule.
  EXPECT_NEAR(j["mode_share_paper_rule"]["cbf"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["paper_rule_s"].get<double>(), 10.0, 1e-6);
  for (const char* k : {"mode_share", "mode_share_paper_rule", "paper_rule_s", "paper_rule_tolerance_mps",
                        "collisions", "min_gap_m", "min_time_headway_s", "accel_min_mps2",
                        "accel_max_mps2", "jerk_p99_mps3", "prevailing_deficit_mean_mps",
                        "prevailing_deficit_p95_mps", "time_10mph_below_prevailing_s",
                        "vsl_compliance_share", "engaged_s", "duration_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j.size(), 16u);
}

TEST(DriveSummary, PaperRuleColoursEgoSpeedAgainstThePostedLimit) {
  DriveSummary s(State::PAPER_RULE_TOLERANCE_MPS);
  const double tol = State::PAPER_RULE_TOLERANCE_MPS, limit = middleway_sim::mph_to_mps(50.0);
  // 10 Hz samples, each 0.1 s: 3 s well below, 2 s just inside -tol, 1 s exactly at the limit,
  // 1 s just inside +tol, 2 s above, 1 s with no valid limit (not counted). The controller's
  // own mode is VSL throughout: the paper's rule must not read it.
  std::vector<std::pair<double, double>> blocks = {{3.0, limit - 3.0},       {2.0, limit - 0.9 * tol},
                                                   {1.0, limit},             {1.0, limit + 0.9 * tol},
                                                   {2.0, limit + 1.1 * tol}, {1.0, NAN}};
  double t = 0.0;
  for (const auto& b : blocks)
    for (int i = 0; i < int(std::lround(b.first * 10)); ++i, t += 0.1)
      s.add_controller(sample(t, State::MODE_VSL, std::isfinite(b.second) ? b.second : 20.0,
                              std::isfinite(b.second) ? limit : NAN));
  s.add_controller(sample(t, State::MODE_VSL, 20.0, NAN));
  const auto j = s.to_json();
  EXPECT_NEAR(j["paper_rule_s"].get<double>(), 9.0, 1e-6);
  EXPECT_NEAR(j["mode_share_paper_rule"]["cbf"].get<double>(), 3.0 / 9.0, 1e-6);
  EXPECT_NEAR(j["mode_share_paper_rule"]["vsl"].get<double>(), 4.0 / 9.0, 1e-6);
  EXPECT_NEAR(j["mode_share_paper_rule"]["middleway"].get<double>(), 2.0 / 9.0, 1e-6);
  EXPECT_NEAR(j["mode_share"]["vsl"].get<double>(), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(j["paper_rule_tolerance_mps"].get<double>(), State::PAPER_RULE_TOLERANCE_MPS);
}

TEST(DriveSummary, HoldBackIsItsOwnStateNeverCbf) {
  DriveSummary s(State::PAPER_RULE_TOLERANCE_MPS);
  // 4 s holding back (the controller labels them CBF: u_safe = 0 < u_nom, no lead), 6 s CBF on a lead.
  for (int i = 0; i <= 100; ++i) s.add_controller(sample(i * 0.1, State::MODE_CBF, 20.0, 25.0, i < 40));
  const auto j = s.to_json();
  EXPECT_NEAR(j["mode_share"]["hold_back"].get<double>(), 0.4, 1e-6);
  EXPECT_NEAR(j["mode_share"]["cbf"].get<double>(), 0.6, 1e-6);
}

TEST(DriveSummary, RefusesABadTolerance) {
  EXPECT_THROW(DriveSummary(NAN), std::invalid_argument);
  EXPECT_THROW(DriveSummary(-0.1), std::invalid_argument);
}
