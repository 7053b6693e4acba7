// The parameter tables (core/params.h) and validate(): every numeric parameter of the three
// nodelets refuses NaN, +Inf, -Inf, a negative and an out-of-range value with a message naming
// it; the rules across parameters; the defaults themselves are valid. The expected ranges are
// written here by hand from README.md "Parameters", not read from the table under test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "middleway_controller/core/middleway_pipeline.h"
#include "middleway_controller/core/params.h"

using namespace middleway_controller;

namespace {
using Range = std::pair<double, double>;

// The documented ranges (README.md "Parameters"; the same numbers as cfg/*.cfg).
const std::map<std::string, Range> kEstimator = {
    {"window_s", {0.5, 30}},          {"min_observations", {0, 10000}}, {"min_distinct_tracks", {1, 16}},
    {"min_long_dist_m", {0, 50}},     {"max_long_dist_m", {10, 254}},   {"max_abs_lat_dist_m", {1, 50}},
    {"score_hold_min", {0, 100}},     {"max_ego_age_s", {0.05, 5}}};
const std::map<std::string, Range> kSelector = {
    {"offset_sport_mps", {0, 15}},   {"offset_normal_mps", {0, 15}}, {"offset_eco_mps", {0, 15}},
    {"v_cap_mps", {0, 40}},          {"max_cruise_age_s", {0.05, 5}}, {"max_radar_age_s", {0.05, 5}},
    {"max_vsl_age_s", {0.1, 30}}};
const std::map<std::string, Range> kController = {
    {"kp", {0, 5}},
    {"nominal_accel_min_mps2", {-3.5, 0}},
    {"nominal_accel_max_mps2", {0, 2}},
    {"ramp_up_mps2", {0.1, 5}},
    {"ramp_down_mps2", {0.1, 5}},
    {"cbf_k", {0.01, 2}},
    {"cbf_t_min_s", {0.5, 5}},
    {"cbf_s_min_m", {2, 50}},
    {"cbf_k1", {0.01, 5}},
    {"cbf_k2", {0.01, 5}},
    {"lead_max_age_s", {0.05, 5}},
    {"lead_stale_decel_mps2", {0.5, 10}},
    {"accel_min_mps2", {-3.5, 0}},
    {"accel_max_mps2", {0, 2}},
    {"jerk_limit_mps3", {0, 50}},
    {"standstill_speed_mps", {0.01, 2}},
    {"standstill_hold_mps2", {-3.5, 0}},
    {"start_done_speed_mps", {0.1, 10}},
    {"fcw_demand_persist_s", {0, 2}},
    {"fcw_ttc_threshold_s", {0, 20}},
    {"fcw_lead_accel_window_s", {0.1, 2}},
    {"fcw_hold_s", {0, 10}},
    {"cut_in_gap_drop_m", {1, 50}},
    {"cut_in_window_s", {0.1, 10}},
    {"cut_in_demand_mps2", {-3.5, 0}},
    {"max_ego_age_s", {0.02, 2}},
    {"watchdog_rate_hz", {1, 100}}};

// Sets one named parameter of a config through its table (the table only locates the field).
struct SetOne {
  std::string name;
  double value;
  bool found = false;
  void real(const char* n, double& field, double, double) {
    if (name == n) field = value, found = true;
  }
  void count(const char* n, std::size_t& field, long long, long long) {
    if (name == n) {
      found = true;
      // a negative or non-finite count cannot be stored: the ROS reader refuses it as a type
      // error; here the nearest representable bad value stands in
      field = std::isfinite(value) && value >= 0 ? static_cast<std::size_t>(value) : static_cast<std::size_t>(-1);
    }
  }
  void flag(const char*, bool&) {}
};

// Collects the table's names and ranges.
struct Collect {
  std::map<std::string, Range> ranges;
  void real(const char* n, double, double lo, double hi) { ranges[n] = {lo, hi}; }
  void count(const char* n, std::size_t, long long lo, long long hi) { ranges[n] = {double(lo), double(hi)}; }
  void flag(const char*, bool) {}
};

template <class Config, class Visit>
void expectEveryBadValueRefused(const std::map<std::string, Range>& documented, Visit visit) {
  Config defaults;
  ASSERT_TRUE(defaults.validate().ok()) << defaults.validate().message();
  Collect table;
  visit(defaults, table);
  EXPECT_EQ(table.ranges, documented);  // the table has exactly the documented parameters
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [name, range] : documented) {
    const double negative = std::min(-1.0, range.first - 1.0);
    for (double bad : {std::nan(""), inf, -inf, negative, range.second + 1.0}) {
      Config c;
      SetOne set{name, bad};
      visit(c, set);
      ASSERT_TRUE(set.found) << name;
      const middleway::ParamCheck check = c.validate();
      EXPECT_FALSE(check.ok()) << name << " = " << bad;
      EXPECT_NE(check.message().find("'" + name + "'"), std::string::npos) << check.message();
    }
    // both ends of the range are accepted unless a rule across parameters forbids them
    for (double good : {range.first, range.second}) {
      Config c;
      SetOne set{name, good};
      visit(c, set);
      const middleway::ParamCheck check = c.validate();
      if (!check.ok()) {
        EXPECT_EQ(check.message().find("parameter '" + name + "'"), std::string::npos) << check.message();
      }
    }
  }
}
}  // namespace

TEST(Params, EstimatorRefusesEveryBadValue) {
  expectEveryBadValueRefused<PrevailingSpeedConfig>(kEstimator,
                                                    [](auto& c, auto& v) { visitEstimatorParams(c, v); });
}

TEST(Params, SelectorRefusesEveryBadValue) {
  expectEveryBadValueRefused<SpeedSelectorConfig>(kSelector, [](auto& c, auto& v) { visitSelectorParams(c, v); });
}

TEST(Params, ControllerRefusesEveryBadValue) {
  expectEveryBadValueRefused<SpeedControllerConfig>(kController,
                                                    [](auto& c, auto& v) { visitControllerParams(c, v); });
}

TEST(Params, MessageNamesParameterValueAndRange) {
  SpeedControllerConfig c;
  c.limits.accel_min_mps2 = std::nan("");
  EXPECT_EQ(c.validate().errors().front(),
            "parameter 'accel_min_mps2' = nan: must be a finite number in [-3.5, 0]");
}

TEST(Params, RulesAcrossParameters) {
  PrevailingSpeedConfig e;
  e.validity.min_long_dist_m = 50.0;
  e.validity.max_long_dist_m = 40.0;  // both in range, but min above max
  EXPECT_FALSE(e.validate().ok());
  EXPECT_NE(e.validate().message().find("min_long_dist_m (50) must be below max_long_dist_m (40)"), std::string::npos);

  SpeedControllerConfig c;
  c.limits.accel_min_mps2 = 0.0;
  c.limits.accel_max_mps2 = 0.0;
  c.nominal_accel_min_mps2 = 0.0;
  c.low_speed.standstill_hold_mps2 = 0.0;
  c.fcw.cut_in_demand_mps2 = 0.0;
  EXPECT_FALSE(c.validate().ok());  // min == max
  SpeedControllerConfig n;
  n.limits.accel_min_mps2 = -2.0;  // the nominal clamp (-3.0) would be wider than the car's
  EXPECT_NE(n.validate().message().find("nominal_accel_min_mps2 (-3) must be at or above accel_min_mps2 (-2)"),
            std::string::npos);
  SpeedControllerConfig s;
  s.low_speed.start_done_speed_mps = 0.2;  // below the standstill speed 0.3
  EXPECT_FALSE(s.validate().ok());
}

// applyOverrides (the design variants of the many-vehicle studies): "<nodelet>/<name>" sets that
// nodelet's field and nothing else. The paper's defaults: t_min 2.0 s, s_min 15 m.
TEST(Params, OverridesSetTheNamedFieldsOnly) {
  MiddlewayPipelineConfig c;
  const middleway::ParamCheck check = c.applyOverrides({{"speed_controller/cbf_t_min_s", 1.0},
                                                        {"prevailing_speed_estimator/min_observations", 20.0},
                                                        {"prevailing_speed_estimator/openpilot_score_hold", 0.0},
                                                        {"prevailing_speed_estimator/max_ego_age_s", 1.0},
                                                        {"speed_selector/offset_sport_mps", 3.0}});
  ASSERT_TRUE(check.ok()) << check.message();
  EXPECT_EQ(c.controller.cbf.t_min_s, 1.0);
  EXPECT_EQ(c.estimator.min_observations, 20u);
  EXPECT_FALSE(c.estimator.validity.openpilot_score_hold);
  EXPECT_EQ(c.estimator.max_ego_age_s, 1.0);
  EXPECT_EQ(c.selector.offset_sport_mps, 3.0);
  // untouched: the barrier's standstill margin, and the controller's own max_ego_age_s
  // (the estimator's namesake was set: the prefix picks the nodelet)
  EXPECT_EQ(c.controller.cbf.s_min_m, 15.0);
  EXPECT_EQ(c.controller.max_ego_age_s, SpeedControllerConfig{}.max_ego_age_s);
  EXPECT_NE(c.controller.max_ego_age_s, 1.0);
  EXPECT_EQ(c.selector.offset_normal_mps, 4.0);
}

TEST(Params, OverridesRefuseUnknownNamesAndValuesNotOfTheirKind) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::string, double>> bad = {
      {"speed_controller/cbf_t_min", 1.0},                 // no such parameter
      {"cbf_t_min_s", 1.0},                                // no nodelet
      {"speed_selector/cbf_t_min_s", 1.0},                 // another nodelet's
      {"prevailing_speed_estimator/car_state_min_rate_hz", 40.0},  // /diagnostics only, not the pipeline's
      {"prevailing_speed_estimator/min_observations", 2.5},
      {"prevailing_speed_estimator/min_observations", -1.0},
      {"prevailing_speed_estimator/openpilot_score_hold", 2.0},
      {"speed_controller/cbf_t_min_s", nan},
      {"speed_controller/cbf_t_min_s", std::numeric_limits<double>::infinity()},
      {"speed_controller/cbf_s_min_m", -std::numeric_limits<double>::infinity()},
      {"prevailing_speed_estimator/min_observations", std::numeric_limits<double>::infinity()},
      {"prevailing_speed_estimator/min_observations", nan},
      {"speed_controller/cbf_t_min_s", 0.4},               // documented range [0.5, 5]
      {"speed_controller/cbf_s_min_m", 51.0},              // [2, 50]
  };
  for (const auto& [name, value] : bad) {
    MiddlewayPipelineConfig c;
    const middleway::ParamCheck check = c.applyOverrides({{name, value}});
    EXPECT_FALSE(check.ok()) << name << " = " << value;
    const std::string bare = name.substr(name.find('/') + 1);
    EXPECT_NE(check.message().find(bare), std::string::npos) << check.message();
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
