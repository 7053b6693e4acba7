#include "middleway_controller/core/cbf_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace middleway_controller {

double CbfFilter::timeGapBound(double gap_m, double v_ego_mps, double v_lead_mps) const {
  const CbfConfig& c = config_;
  return c.k / c.t_min_s * (gap_m - (c.t_min_s * v_ego_mps + c.s_min_m)) + (v_lead_mps - v_ego_mps) / c.t_min_s;
}

double CbfFilter::collisionBound(double gap_m, double v_ego_mps, double v_lead_mps) const {
  const CbfConfig& c = config_;
  return (c.k1 + c.k2) * (v_lead_mps - v_ego_mps) + c.k1 * c.k2 * (gap_m - c.s_min_m);
}

CbfResult CbfFilter::evaluate(double t_now_s, double v_ego_mps, const std::optional<LeadMeasurement>& lead) const {
  CbfResult r;
  const double age_s = lead ? t_now_s - lead->t_s : std::numeric_limits<double>::infinity();
  r.lead_stale = !(age_s <= config_.lead_max_age_s);  // also true for NaN
  if (r.lead_stale) {
    // Unknown road ahead: do not accelerate.
    r.hold_back = true;
    if (!lead) {
      r.hold_back_reason = "no lead message received";
    } else {
      char buf[120];
      std::snprintf(buf, sizeof buf, "lead information %.2f s old (max %.2f s)", age_s, config_.lead_max_age_s);
      r.hold_back_reason = buf;
    }
    r.u_safe_mps2 = 0.0;
  }
  if (!lead || !lead->present) return r;  // fresh "no lead": no constraint
  double gap_m = lead->gap_m;
  // v_l from the relative speed: the ego speed now stands in for the ego speed at the stamp.
  double v_lead_mps = v_ego_mps + lead->rel_speed_mps;
  if (r.lead_stale) {
    // Worst case since the stamp: the lead braked at lead_stale_decel_mps2 (down to rest)
    // while we kept our speed.
    const double b = std::max(config_.lead_stale_decel_mps2, 1e-6);
    const double v_l0 = std::max(v_lead_mps, 0.0);
    const double tau_s = std::max(age_s, 0.0);
    const double tau_brake_s = std::min(tau_s, v_l0 / b);
    const double lead_travel_m = v_l0 * tau_brake_s - 0.5 * b * tau_brake_s * tau_brake_s;
    gap_m = gap_m + lead_travel_m - v_ego_mps * tau_s;
    v_lead_mps = v_l0 - b * tau_brake_s;
  }
  r.lead_used = true;
  r.gap_m = gap_m;
  r.v_lead_mps = v_lead_mps;
  r.u_tg_mps2 = timeGapBound(gap_m, v_ego_mps, v_lead_mps);
  if (config_.collision_barrier) r.u_ca_mps2 = collisionBound(gap_m, v_ego_mps, v_lead_mps);
  r.u_barrier_mps2 = std::min(r.u_tg_mps2, r.u_ca_mps2);
  r.u_safe_mps2 = std::min(r.u_safe_mps2, r.u_barrier_mps2);
  return r;
}

double AccelLimiter::apply(double t_s, double u_request_mps2, bool barrier_active) {
  const AccelLimitConfig& c = config_;
  const double u_clamped = std::clamp(u_request_mps2, c.accel_min_mps2, c.accel_max_mps2);
  double u = u_clamped;
  if (c.jerk_limit_mps3 > 0.0 && last_u_mps2_) {
    double dt_s = 0.0;  // right after reset(u0): start from u0
    bool restart = false;
    if (last_t_s_) {
      dt_s = t_s - *last_t_s_;
      restart = !(dt_s >= 0.0 && dt_s <= c.max_step_s);  // a gap or time going back
    }
    if (!restart) {
      const double du = c.jerk_limit_mps3 * dt_s;
      u = std::clamp(u_clamped, *last_u_mps2_ - du, *last_u_mps2_ + du);
      if (barrier_active && c.barrier_bypasses_jerk_limit) u = std::min(u, u_clamped);
    }
  }
  last_t_s_ = t_s;
  last_u_mps2_ = u;
  return u;
}

}  // namespace middleway_controller
