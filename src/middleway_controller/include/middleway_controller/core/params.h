// The parameter table of each nodelet, written once: the ROS parameter name (also the name in
// cfg/*.cfg and config/middleway.yaml), the core struct field that holds its default, and its
// documented range. Visitors use it to validate (validate()), to read overrides from ROS
// (src/ros/params_ros.h), to apply dynamic_reconfigure and to print the defaults
// (middleway_controller_print_defaults, which a test compares with the .cfg and yaml files).
//
// A visitor has
//   real(name, double& field, lo, hi)       finite, lo <= value <= hi
//   count(name, std::size_t& field, lo, hi) whole number, lo <= value <= hi
//   flag(name, bool& field)
// (templated on constness, so the same table serves const and mutable configs). ROS-free.
#pragma once

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "middleway_controller/core/prevailing_speed_estimator.h"
#include "middleway_controller/core/speed_controller.h"
#include "middleway_controller/core/speed_selector.h"

namespace middleway_controller {

template <class C, class V>  // C: [const] PrevailingSpeedConfig
void visitEstimatorParams(C& c, V& v) {
  v.real("window_s", c.window_s, 0.5, 30.0);
  v.count("min_observations", c.min_observations, 0, 10000);
  v.count("min_distinct_tracks", c.min_distinct_tracks, 1, 16);
  v.real("min_long_dist_m", c.validity.min_long_dist_m, 0.0, 50.0);
  v.real("max_long_dist_m", c.validity.max_long_dist_m, 10.0, 254.0);
  v.real("max_abs_lat_dist_m", c.validity.max_abs_lat_dist_m, 1.0, 50.0);
  v.flag("openpilot_score_hold", c.validity.openpilot_score_hold);
  v.real("score_hold_min", c.validity.score_hold_min, 0.0, 100.0);
  v.real("max_ego_age_s", c.max_ego_age_s, 0.05, 5.0);
}

template <class C, class V>  // C: [const] SpeedSelectorConfig
void visitSelectorParams(C& c, V& v) {
  v.real("offset_sport_mps", c.offset_sport_mps, 0.0, 15.0);
  v.real("offset_normal_mps", c.offset_normal_mps, 0.0, 15.0);
  v.real("offset_eco_mps", c.offset_eco_mps, 0.0, 15.0);
  v.real("v_cap_mps", c.v_cap_mps, 0.0, 40.0);
  v.real("max_cruise_age_s", c.max_cruise_age_s, 0.05, 5.0);
  v.real("max_radar_age_s", c.max_radar_age_s, 0.05, 5.0);
  v.real("max_vsl_age_s", c.max_vsl_age_s, 0.1, 30.0);
}

template <class C, class V>  // C: [const] SpeedControllerConfig
void visitControllerParams(C& c, V& v) {
  v.real("kp", c.kp, 0.0, 5.0);
  v.real("nominal_accel_min_mps2", c.nominal_accel_min_mps2, -3.5, 0.0);
  v.real("nominal_accel_max_mps2", c.nominal_accel_max_mps2, 0.0, 2.0);
  v.real("ramp_up_mps2", c.ramp.rate_up_mps2, 0.1, 5.0);
  v.real("ramp_down_mps2", c.ramp.rate_down_mps2, 0.1, 5.0);
  v.real("cbf_k", c.cbf.k, 0.01, 2.0);
  v.real("cbf_t_min_s", c.cbf.t_min_s, 0.5, 5.0);
  v.real("cbf_s_min_m", c.cbf.s_min_m, 2.0, 50.0);
  v.flag("collision_barrier", c.cbf.collision_barrier);
  v.real("cbf_k1", c.cbf.k1, 0.01, 5.0);
  v.real("cbf_k2", c.cbf.k2, 0.01, 5.0);
  v.real("lead_max_age_s", c.cbf.lead_max_age_s, 0.05, 5.0);
  v.real("lead_stale_decel_mps2", c.cbf.lead_stale_decel_mps2, 0.5, 10.0);
  v.real("accel_min_mps2", c.limits.accel_min_mps2, -3.5, 0.0);
  v.real("accel_max_mps2", c.limits.accel_max_mps2, 0.0, 2.0);
  v.real("jerk_limit_mps3", c.limits.jerk_limit_mps3, 0.0, 50.0);
  v.flag("barrier_bypasses_jerk_limit", c.limits.barrier_bypasses_jerk_limit);
  v.real("standstill_speed_mps", c.low_speed.standstill_speed_mps, 0.01, 2.0);
  v.real("standstill_hold_mps2", c.low_speed.standstill_hold_mps2, -3.5, 0.0);
  v.real("start_done_speed_mps", c.low_speed.start_done_speed_mps, 0.1, 10.0);
  v.real("fcw_demand_persist_s", c.fcw.demand_persist_s, 0.0, 2.0);
  v.real("fcw_ttc_threshold_s", c.fcw.ttc_threshold_s, 0.0, 20.0);
  v.real("fcw_lead_accel_window_s", c.fcw.lead_accel_window_s, 0.1, 2.0);
  v.real("fcw_hold_s", c.fcw.hold_s, 0.0, 10.0);
  v.real("cut_in_gap_drop_m", c.fcw.cut_in_gap_drop_m, 1.0, 50.0);
  v.real("cut_in_window_s", c.fcw.cut_in_window_s, 0.1, 10.0);
  v.real("cut_in_demand_mps2", c.fcw.cut_in_demand_mps2, -3.5, 0.0);
  v.real("max_ego_age_s", c.max_ego_age_s, 0.02, 2.0);
  v.real("watchdog_rate_hz", c.watchdog_rate_hz, 1.0, 100.0);
}

// Runs the range checks of a table into a ParamCheck.
class ParamRangeCheck {
 public:
  explicit ParamRangeCheck(middleway::ParamCheck& check) : check_(check) {}
  void real(const char* name, double value, double lo, double hi) { check_.range(name, value, lo, hi); }
  void count(const char* name, std::size_t value, long long lo, long long hi) {
    check_.integer(name, static_cast<long long>(value), lo, hi);
  }
  void flag(const char*, bool) {}

 private:
  middleway::ParamCheck& check_;
};

// Sets the parameters of one table that a map names (parameter name -> value; a count a whole
// number >= 0, a flag 0 or 1), leaving the others at their values, and records each value that
// is not of its parameter's kind. The ranges are validate()'s. Names seen are collected, so the
// caller can refuse the names no table has (MiddlewayPipelineConfig::applyOverrides).
class ParamOverride {
 public:
  ParamOverride(const std::map<std::string, double>& values, middleway::ParamCheck& check)
      : values_(values), check_(check) {}
  void real(const char* name, double& field, double, double) {
    if (const double* v = find(name)) field = *v;
  }
  void count(const char* name, std::size_t& field, long long, long long) {
    const double* v = find(name);
    if (v == nullptr) return;
    if (std::isfinite(*v) && *v >= 0.0 && std::floor(*v) == *v && *v < 1e15) {
      field = static_cast<std::size_t>(*v);
    } else {
      check_.require(false, std::string(name) + " = " + middleway::ParamCheck::format(*v) + ": expected a whole number >= 0");
    }
  }
  void flag(const char* name, bool& field) {
    const double* v = find(name);
    if (v == nullptr) return;
    if (*v == 0.0 || *v == 1.0) {
      field = *v == 1.0;
    } else {
      check_.require(false, std::string(name) + " = " + middleway::ParamCheck::format(*v) + ": expected 0 or 1");
    }
  }
  const std::set<std::string>& used() const { return used_; }

 private:
  const double* find(const char* name) {
    const auto it = values_.find(name);
    if (it == values_.end()) return nullptr;
    used_.insert(it->first);
    return &it->second;
  }
  const std::map<std::string, double>& values_;
  middleway::ParamCheck& check_;
  std::set<std::string> used_;
};

}  // namespace middleway_controller
