#include "middleway_controller/core/middleway_pipeline.h"

#include <cmath>
#include <set>
#include <string>

#include "middleway_controller/core/params.h"

namespace middleway_controller {

namespace {
bool finite(double a) { return std::isfinite(a); }
bool finite(double a, double b) { return std::isfinite(a) && std::isfinite(b); }
}  // namespace

namespace {
void mergePrefixed(middleway::ParamCheck& into, const middleway::ParamCheck& part, const std::string& prefix) {
  for (const std::string& e : part.errors()) into.require(false, prefix + ": " + e);
}
}  // namespace

middleway::ParamCheck MiddlewayPipelineConfig::validate() const {
  middleway::ParamCheck check;
  mergePrefixed(check, estimator.validate(), "estimator");
  mergePrefixed(check, selector.validate(), "selector");
  mergePrefixed(check, controller.validate(), "controller");
  return check;
}

middleway::ParamCheck MiddlewayPipelineConfig::applyOverrides(const std::map<std::string, double>& values) {
  middleway::ParamCheck check;
  std::set<std::string> used;
  const auto visit = [&](const std::string& nodelet, auto&& visit_table) {
    std::map<std::string, double> mine;   // this nodelet's names, without its prefix
    for (const auto& [name, value] : values) {
      if (name.rfind(nodelet + "/", 0) == 0) mine[name.substr(nodelet.size() + 1)] = value;
    }
    ParamOverride apply(mine, check);
    visit_table(apply);
    for (const std::string& n : apply.used()) used.insert(nodelet + "/" + n);
  };
  visit("prevailing_speed_estimator", [&](ParamOverride& v) { visitEstimatorParams(estimator, v); });
  visit("speed_selector", [&](ParamOverride& v) { visitSelectorParams(selector, v); });
  visit("speed_controller", [&](ParamOverride& v) { visitControllerParams(controller, v); });
  for (const auto& [name, value] : values) {
    if (used.count(name) == 0) {
      check.require(false, "unknown parameter " + name +
                               " (expected prevailing_speed_estimator/, speed_selector/ or speed_controller/ and a "
                               "pipeline parameter of core/params.h)");
    }
  }
  if (!check.ok()) return check;
  return validate();
}

MiddlewayPipeline::MiddlewayPipeline(MiddlewayPipelineConfig config) { setConfig(config); }

// As the nodelets' apply(): each struct to its class, the freshness limits from the same structs.
void MiddlewayPipeline::setConfig(const MiddlewayPipelineConfig& config) {
  config_ = config;
  estimator_.setConfig(config.estimator);
  selector_.setConfig(config.selector);
  cruise_fresh_.setMaxAge(config.selector.max_cruise_age_s);
  radar_fresh_.setMaxAge(config.selector.max_radar_age_s);
  vsl_fresh_.setMaxAge(config.selector.max_vsl_age_s);
  controller_.setConfig(config.controller);
  ego_fresh_.setMaxAge(config.controller.max_ego_age_s);
}

void MiddlewayPipeline::reset() {
  const MiddlewayPipelineConfig config = config_;
  *this = MiddlewayPipeline(config);
}

std::uint64_t MiddlewayPipeline::rejectedNonFinite() const {
  return estimator_.rejectedNonFinite() + estimator_rejected_ + selector_rejected_ + controller_rejected_;
}

// selector_nodelet onCruise
bool MiddlewayPipeline::addCruise(const CruiseInput& in) {
  if (!finite(in.set_speed_mps, in.t_s)) {
    ++selector_rejected_;
    return false;
  }
  cruise_ = in;
  cruise_fresh_.mark(in.t_s);
  return true;
}

// selector_nodelet onVsl: a valid state must carry a finite limit; an invalid one may be NaN.
bool MiddlewayPipeline::addVsl(const VslInput& in) {
  if (!finite(in.t_s) || (in.valid && !finite(in.posted_limit_mps))) {
    ++selector_rejected_;
    return false;
  }
  vsl_ = in;
  vsl_fresh_.mark(in.t_s);
  return true;
}

// controller_nodelet onLead
bool MiddlewayPipeline::addLead(const LeadInput& in) {
  if (!finite(in.t_s) || (in.valid && !finite(in.distance_m, in.rel_speed_mps))) {
    ++controller_rejected_;
    return false;
  }
  lead_ = LeadMeasurement{in.valid, in.distance_m, in.rel_speed_mps, in.t_s};
  return true;
}

// estimator_nodelet onRadarTracks, then selector_nodelet onPrevailing with its output.
PrevailingSpeedEstimate MiddlewayPipeline::addRadarCycle(double t_s, const std::vector<RadarTrackObservation>& tracks) {
  const std::optional<double> v_ego = ego_history_.at(t_s, config_.estimator.max_ego_age_s);
  if (v_ego) estimator_.addRadarCycle(t_s, *v_ego, tracks);
  const PrevailingSpeedEstimate est = estimator_.estimate(t_s);
  Prevailing pr;
  pr.valid = est.v_pr_mps.has_value();
  pr.v_pr_mps = est.v_pr_mps.value_or(0.0);
  pr.num_observations = static_cast<std::uint32_t>(est.num_observations);
  pr.rejected_nonfinite = estimator_.rejectedNonFinite() + estimator_rejected_;
  if (!finite(pr.v_pr_mps, t_s)) {
    ++selector_rejected_;
  } else {
    pr_ = pr;
    radar_fresh_.mark(t_s);
  }
  return est;
}

std::optional<PipelineState> MiddlewayPipeline::addVehicleState(double t_s, double v_ego_mps, DriveMode drive_mode) {
  return addVehicleState(t_s, v_ego_mps, drive_mode, t_s);
}

std::optional<PipelineState> MiddlewayPipeline::addVehicleState(double t_s, double v_ego_mps, DriveMode drive_mode,
                                                                double now_s) {
  // estimator_nodelet onVehicleState
  if (!ego_history_.add(t_s, v_ego_mps)) ++estimator_rejected_;
  // selector_nodelet onVehicleState
  if (!finite(v_ego_mps, t_s)) {
    ++selector_rejected_;
    return std::nullopt;
  }
  PipelineState s;
  s.t_s = t_s;
  s.stale_cruise = cruise_fresh_.stale(now_s);
  s.stale_radar = radar_fresh_.stale(now_s);
  s.stale_vsl = vsl_fresh_.stale(now_s);
  SpeedSelectorInput in;
  in.v_ego_mps = v_ego_mps;
  in.drive_mode = static_cast<std::uint8_t>(drive_mode) <= 2 ? drive_mode : DriveMode::kNormal;
  in.engaged = !s.stale_cruise && cruise_->controls_allowed;
  in.v_set_mps = cruise_ ? cruise_->set_speed_mps : 0.0;
  if (!s.stale_vsl && vsl_->valid && vsl_->in_corridor) in.v_vsl_mps = vsl_->posted_limit_mps;
  if (!s.stale_radar && pr_->valid) in.v_pr_mps = pr_->v_pr_mps;
  const SpeedSelection sel = selector_.select(in);
  s.mode = sel.mode;
  s.engaged = in.engaged;
  s.drive_mode = in.drive_mode;
  s.v_ego_mps = v_ego_mps;
  s.v_pr_valid = in.v_pr_mps.has_value();
  s.v_pr_mps = in.v_pr_mps.value_or(0.0);
  s.num_observations = (pr_ && !s.stale_radar) ? pr_->num_observations : 0;
  s.vsl_valid = in.v_vsl_mps.has_value();
  s.v_vsl_mps = in.v_vsl_mps.value_or(std::numeric_limits<double>::quiet_NaN());
  s.v_set_mps = in.v_set_mps;
  s.v_offset_mps = sel.v_offset_mps;
  s.v_mid_mps = sel.v_mid_mps;
  s.v_des_mps = sel.v_des_mps;
  const std::uint64_t setpoint_rejected = selector_rejected_ + (pr_ ? pr_->rejected_nonfinite : 0);
  last_setpoint_ = s;
  last_setpoint_->rejected_nonfinite = setpoint_rejected;

  // controller_nodelet onSetpoint
  ego_fresh_.mark(t_s);
  s.stale_ego = ego_fresh_.stale(now_s);
  if (s.stale_ego) {
    controller_.reset();
    s.mode = Mode::kDisengaged;
  } else {
    ControlInput ci;
    ci.t_s = t_s;
    ci.engaged = s.engaged;
    ci.v_ego_mps = v_ego_mps;
    ci.v_des_mps = s.v_des_mps;
    ci.selector_mode = sel.mode;
    ci.lead = lead_;
    const ControlOutput out = controller_.step(ci);
    copyControlOutput(out, s);
    s.fcw_ttc_s = out.fcw.ttc_s;
    s.standstill_hold = out.standstill_hold;
    s.starting_off = out.starting_off;
    s.command_published = !s.stale_cruise;
  }
  s.lead_age_s = lead_ ? t_s - lead_->t_s : std::numeric_limits<double>::quiet_NaN();
  s.stale_lead = !lead_ || !(t_s - lead_->t_s <= controller_.config().cbf.lead_max_age_s);
  s.rejected_nonfinite = setpoint_rejected + controller_rejected_;
  return s;
}

std::optional<PipelineState> MiddlewayPipeline::watchdog(double now_s) {
  if (!ego_fresh_.stale(now_s) || now_s == 0.0) return std::nullopt;
  controller_.reset();
  PipelineState s;
  const std::uint64_t setpoint_rejected = last_setpoint_ ? last_setpoint_->rejected_nonfinite : 0;
  if (last_setpoint_) {
    s = *last_setpoint_;  // the selector's fields of the last cycle, the controller's cleared
    s.lead_valid = false;
    s.lead_stale_propagated = false;
  }
  s.t_s = now_s;
  s.mode = Mode::kDisengaged;
  s.engaged = false;
  s.stale_ego = true;
  s.stale_lead = true;
  s.command_published = false;
  s.u_mps2 = std::numeric_limits<double>::quiet_NaN();
  s.rejected_nonfinite = controller_rejected_ + setpoint_rejected;
  return s;
}

}  // namespace middleway_controller
