// A point-mass ego (u is its acceleration, applied for one controller period) behind a
// point-mass lead with a scripted acceleration profile, with the full SpeedController (ramp,
// P, barriers, clamp, jerk limit) in the loop at 50 Hz. Shared by the closed-loop tests and
// tools/cbf_closed_loop_trace.cpp (the README's figure).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include "middleway_controller/core/speed_controller.h"

namespace middleway_controller {
namespace point_mass {

constexpr double kDtS = 0.02;

struct LoopResult {
  double min_gap_m = 1e9;
  double min_h_m = 1e9;           // min of s - (t_min v + s_min)
  double min_h_ratio = 1e9;       // min of h(t) / (h0 e^{-k t}) while h < 0 (recovery check)
  bool clamp_saturated = false;   // the barrier asked for less than accel_min
  double final_h_m = 0.0;
};

// One sample of the loop: time, gap, ego and lead speed, command, barrier value h.
using Trace = std::function<void(double t_s, double gap_m, double v_mps, double v_lead_mps, double u_mps2, double h_m)>;

// lead_accel(t) gives the lead's acceleration; neither vehicle reverses.
inline LoopResult simulate(double v0, double v_lead0, double gap0, double v_des, double duration_s,
                           const std::function<double(double)>& lead_accel, SpeedControllerConfig cfg = {},
                           const Trace& trace = nullptr) {
  SpeedController ctl(cfg);
  const CbfConfig& c = cfg.cbf;
  double v = v0, vl = v_lead0, s = gap0;
  LoopResult run;
  const double h0 = s - (c.t_min_s * v + c.s_min_m);
  for (double t = 0.0; t < duration_s; t += kDtS) {
    ControlInput in;
    in.t_s = t;
    in.engaged = true;
    in.v_ego_mps = v;
    in.v_des_mps = v_des;
    in.selector_mode = Mode::kNormal;
    in.lead = LeadMeasurement{true, s, vl - v, t};
    const ControlOutput out = ctl.step(in);
    if (out.cbf.u_safe_mps2 < cfg.limits.accel_min_mps2) run.clamp_saturated = true;
    const double h = s - (c.t_min_s * v + c.s_min_m);
    if (trace) trace(t, s, v, vl, out.u_mps2, h);
    run.min_gap_m = std::min(run.min_gap_m, s);
    run.min_h_m = std::min(run.min_h_m, h);
    if (h0 < 0.0 && h < 0.0) run.min_h_ratio = std::min(run.min_h_ratio, (h0 * std::exp(-c.k * t)) / h);
    // exact integration over one period with constant accelerations
    const double a = (v <= 0.0 && out.u_mps2 < 0.0) ? 0.0 : out.u_mps2;
    double al = lead_accel(t);
    if (vl <= 0.0 && al < 0.0) al = 0.0;
    s += (vl - v) * kDtS + 0.5 * (al - a) * kDtS * kDtS;
    v = std::max(0.0, v + a * kDtS);
    vl = std::max(0.0, vl + al * kDtS);
  }
  run.final_h_m = s - (c.t_min_s * v + c.s_min_m);
  return run;
}

inline double brakeTo(double t, double t_start, double accel, double t_end) {
  return (t >= t_start && t < t_end) ? accel : 0.0;
}

}  // namespace point_mass
}  // namespace middleway_controller
