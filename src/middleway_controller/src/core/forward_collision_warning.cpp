#include "middleway_controller/core/forward_collision_warning.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace middleway_controller {

namespace {
// Time for a vehicle at v braking at a (<= 0) to stop; +Inf when it never does.
double stopTime(double v_mps, double a_mps2) {
  if (v_mps <= 0.0) return 0.0;
  return a_mps2 < 0.0 ? v_mps / -a_mps2 : std::numeric_limits<double>::infinity();
}

// Smallest tau in [0, span] with g + dv tau + 0.5 da tau^2 <= 0, if any (g > 0).
std::optional<double> firstRoot(double g, double dv, double da, double span) {
  const double a = 0.5 * da;
  std::optional<double> best;
  auto consider = [&](double tau) {
    if (tau >= 0.0 && tau <= span && (!best || tau < *best)) best = tau;
  };
  if (std::abs(a) < 1e-12) {
    if (dv < -1e-9) consider(-g / dv);
    return best;
  }
  const double disc = dv * dv - 4.0 * a * g;
  if (disc < 0.0) return best;
  const double r = std::sqrt(disc);
  consider((-dv - r) / (2.0 * a));
  consider((-dv + r) / (2.0 * a));
  return best;
}

std::string format(const char* fmt, double a, double b, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}
}  // namespace

std::optional<double> timeToContact(double gap_m, double v_ego_mps, double a_ego_mps2, double v_lead_mps,
                                    double a_lead_mps2) {
  if (!(gap_m > 0.0)) return 0.0;
  const double t_e = stopTime(v_ego_mps, a_ego_mps2);
  const double t_l = stopTime(v_lead_mps, a_lead_mps2);
  double t0 = 0.0, g = gap_m, ve = std::max(v_ego_mps, 0.0), vl = std::max(v_lead_mps, 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (double t1 : {std::min(t_e, t_l), std::max(t_e, t_l), inf}) {
    if (t1 < t0) continue;
    const double ae = t0 < t_e ? a_ego_mps2 : 0.0;
    const double al = t0 < t_l ? a_lead_mps2 : 0.0;
    const double span = t1 - t0;
    if (auto tau = firstRoot(g, vl - ve, al - ae, span)) return t0 + *tau;
    if (std::isinf(t1)) break;
    g += (vl - ve) * span + 0.5 * (al - ae) * span * span;
    ve = std::max(0.0, ve + ae * span);
    vl = std::max(0.0, vl + al * span);
    t0 = t1;
  }
  return std::nullopt;
}

void ForwardCollisionWarning::reset() {
  speeds_.clear();
  jumps_.clear();
  had_lead_ = false;
  demand_since_s_.reset();
  last_cause_s_.reset();
  last_reason_.clear();
  active_ = false;
}

double ForwardCollisionWarning::leadAccel(double t_now_s) const {
  // least-squares slope of v_lead over the window; 0 with too little data
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  for (const LeadSample& s : speeds_) {
    if (s.t_s < t_now_s - config_.lead_accel_window_s) continue;
    const double t = s.t_s - t_now_s;
    n += 1;
    st += t;
    sv += s.v_lead_mps;
    stt += t * t;
    stv += t * s.v_lead_mps;
  }
  const double den = n * stt - st * st;
  if (n < 3 || den <= 1e-12) return 0.0;
  return (n * stv - st * sv) / den;
}

FcwOutput ForwardCollisionWarning::update(const FcwInput& in) {
  FcwOutput out;
  const FcwConfig& c = config_;
  std::string cause;

  if (in.lead_fresh) {
    // Gap change the relative speed does not explain: a different (cut-in) vehicle.
    double jump_m = 0.0;
    bool appeared = !had_lead_;
    if (!speeds_.empty()) {
      const LeadSample& p = speeds_.back();
      const double dt_s = in.t_s - p.t_s;
      if (dt_s >= 0.0 && dt_s <= c.cut_in_window_s) {
        jump_m = in.gap_m - (p.gap_m + (p.v_lead_mps - p.v_ego_mps) * dt_s);
      } else {
        appeared = true;
      }
    }
    if (appeared || std::abs(jump_m) > c.cut_in_gap_drop_m) speeds_.clear();  // a new vehicle
    speeds_.push_back({in.t_s, in.gap_m, in.v_lead_mps, in.v_ego_mps});
    while (!speeds_.empty() && speeds_.front().t_s < in.t_s - std::max(c.lead_accel_window_s, 0.0) - 1e-9) {
      speeds_.pop_front();
    }
    if (jump_m != 0.0) jumps_.emplace_back(in.t_s, jump_m);
    while (!jumps_.empty() && jumps_.front().first < in.t_s - c.cut_in_window_s) jumps_.pop_front();
    double drop_m = 0.0;
    for (const auto& j : jumps_) drop_m -= j.second;
    had_lead_ = true;

    out.lead_accel_mps2 = leadAccel(in.t_s);
    const double a_lead = std::min(out.lead_accel_mps2, 0.0);  // an accelerating lead: constant speed
    const auto ttc = timeToContact(in.gap_m, in.v_ego_mps, in.authority_mps2, in.v_lead_mps, a_lead);
    if (ttc) out.ttc_s = *ttc;

    if (in.engaged && in.u_barrier_mps2 < c.cut_in_demand_mps2 && (drop_m > c.cut_in_gap_drop_m || appeared)) {
      cause = format("cut-in: a vehicle %.1f m ahead (gap %.1f m shorter than the closing speed explains), "
                     "barrier asks %.2f m/s^2",
                     in.gap_m, appeared ? 0.0 : drop_m, in.u_barrier_mps2);
      if (appeared) {
        cause = format("cut-in: a vehicle appeared %.1f m ahead, barrier asks %.2f m/s^2", in.gap_m,
                       in.u_barrier_mps2);
      }
    } else if (in.engaged && ttc && *ttc < c.ttc_threshold_s) {
      cause = format("collision in %.1f s even at the ACC's %.2f m/s^2 (lead decelerating %.1f m/s^2)", *ttc,
                     in.authority_mps2, out.lead_accel_mps2);
    }
  } else {
    speeds_.clear();
    jumps_.clear();
    had_lead_ = false;
  }

  // The barrier's demand beyond the authority, sustained (a fresh or propagated lead).
  if (c.demand_persist_s > 0.0 && in.engaged && in.u_barrier_mps2 < in.authority_mps2) {
    if (!demand_since_s_) demand_since_s_ = in.t_s;
    if (cause.empty() && in.t_s - *demand_since_s_ >= c.demand_persist_s) {
      cause = format("barrier asks %.2f m/s^2, beyond the ACC's %.2f m/s^2 for %.2f s", in.u_barrier_mps2,
                     in.authority_mps2, in.t_s - *demand_since_s_);
    }
  } else {
    demand_since_s_.reset();
  }

  if (!cause.empty()) {
    if (!active_) ++warnings_;
    active_ = true;
    last_cause_s_ = in.t_s;
    last_reason_ = cause;
  } else if (active_ && last_cause_s_ && !(in.t_s - *last_cause_s_ < c.hold_s && in.t_s >= *last_cause_s_)) {
    active_ = false;
  }
  if (!in.engaged) active_ = false;  // the driver is driving: no take-over request
  out.fcw = active_;
  if (active_) out.reason = cause.empty() ? last_reason_ + " (held)" : cause;
  return out;
}

}  // namespace middleway_controller
