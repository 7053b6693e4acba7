// A point-mass ego (u is its acceleration, applied for one controller period) behind a
// point-mass lead with a scripted acceleration profile, with the full SpeedController (ramp,
// P, barriers, low-speed rules, clamp, jerk limit, forward-collision warning) in the loop at
// 50 Hz. Shared by the closed-loop tests and the tools (the README's figures and tables).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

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
  bool collision = false;         // the gap reached 0 (the run stops there)
  std::optional<double> first_fcw_s;  // first cycle with the warning on
  int fcw_onsets = 0;
};

// The two vehicles between controller cycles.
struct Vehicles {
  double s = 0.0, v = 0.0, vl = 0.0;
  // exact integration over dt with constant accelerations; neither vehicle reverses
  void advance(double a, double al, double dt = kDtS) {
    if (v <= 0.0 && a < 0.0) a = 0.0;
    if (vl <= 0.0 && al < 0.0) al = 0.0;
    // stop exactly when a vehicle reaches rest inside the step
    const double te = a < 0.0 ? std::min(dt, v / -a) : dt;
    const double tl = al < 0.0 ? std::min(dt, vl / -al) : dt;
    const double xe = v * te + 0.5 * a * te * te;
    const double xl = vl * tl + 0.5 * al * tl * tl;
    s += xl - xe;
    v = std::max(0.0, v + a * dt);
    vl = std::max(0.0, vl + al * dt);
  }
};

// One sample of the loop: time, gap, ego and lead speed, command, barrier value h.
using Trace = std::function<void(double t_s, double gap_m, double v_mps, double v_lead_mps, double u_mps2, double h_m)>;

inline ControlInput cycleInput(double t, const Vehicles& x, double v_des) {
  ControlInput in;
  in.t_s = t;
  in.engaged = true;
  in.v_ego_mps = x.v;
  in.v_des_mps = v_des;
  in.selector_mode = Mode::kNormal;
  in.lead = LeadMeasurement{true, x.s, x.vl - x.v, t};
  return in;
}

// lead_accel(t) gives the lead's acceleration.
inline LoopResult simulate(double v0, double v_lead0, double gap0, double v_des, double duration_s,
                           const std::function<double(double)>& lead_accel, SpeedControllerConfig cfg = {},
                           const Trace& trace = nullptr) {
  SpeedController ctl(cfg);
  const CbfConfig& c = cfg.cbf;
  Vehicles x{gap0, v0, v_lead0};
  LoopResult run;
  const double h0 = x.s - (c.t_min_s * x.v + c.s_min_m);
  bool fcw_was = false;
  for (int k = 0; k * kDtS < duration_s; ++k) {
    const double t = k * kDtS;
    const ControlOutput out = ctl.step(cycleInput(t, x, v_des));
    if (out.cbf.u_safe_mps2 < cfg.limits.accel_min_mps2) run.clamp_saturated = true;
    if (out.fcw.fcw && !fcw_was) {
      ++run.fcw_onsets;
      if (!run.first_fcw_s) run.first_fcw_s = t;
    }
    fcw_was = out.fcw.fcw;
    const double h = x.s - (c.t_min_s * x.v + c.s_min_m);
    if (trace) trace(t, x.s, x.v, x.vl, out.u_mps2, h);
    run.min_gap_m = std::min(run.min_gap_m, x.s);
    run.min_h_m = std::min(run.min_h_m, h);
    if (h0 < 0.0 && h < 0.0) run.min_h_ratio = std::min(run.min_h_ratio, (h0 * std::exp(-c.k * t)) / h);
    if (x.s <= 0.0) {
      run.collision = true;
      break;
    }
    x.advance(out.u_mps2, lead_accel(t));
  }
  run.final_h_m = x.s - (c.t_min_s * x.v + c.s_min_m);
  return run;
}

inline double brakeTo(double t, double t_start, double accel, double t_end) {
  return (t >= t_start && t < t_end) ? accel : 0.0;
}

// ---- The driver's last chance (independent of the warning code) --------------------------
// A driver warned at t_w reacts after reaction_s (the car keeps following the controller's
// commands meanwhile) and then brakes at driver_mps2 to rest. The collision is avoidable from
// t_w when the gap stays above 0 to the end. This is decided by simulating that branch
// (the loop's own integration, at 5 ms while the driver brakes), not by the warning's formula.
struct DriverModel {
  double reaction_s = 1.5;
  double driver_mps2 = -8.0;
};

struct Scenario {
  double v0 = 30.0;          // ego and lead speed at the start
  double gap0 = 75.0;
  double lead_decel = -6.0;  // from t_brake to rest
  double t_brake = 2.0;
  double v_des = 30.0;
  double duration_s = 40.0;
  double leadAccel(double t) const { return t >= t_brake ? lead_decel : 0.0; }
};

inline bool branchAvoids(const Scenario& sc, SpeedController ctl, Vehicles x, int k0, const DriverModel& d) {
  const int reaction_steps = static_cast<int>(std::lround(d.reaction_s / kDtS));
  for (int k = k0; k < k0 + reaction_steps; ++k) {
    const double t = k * kDtS;
    if (x.s <= 0.0) return false;
    const ControlOutput out = ctl.step(cycleInput(t, x, sc.v_des));
    x.advance(out.u_mps2, sc.leadAccel(t));
  }
  constexpr double kFineS = 0.005;
  double t = (k0 + reaction_steps) * kDtS;
  while (x.v > 0.0) {
    if (x.s <= 0.0) return false;
    x.advance(d.driver_mps2, sc.leadAccel(t), kFineS);
    t += kFineS;
  }
  return x.s > 0.0;
}

struct EnvelopeCase {
  Scenario sc;
  bool collision = false;              // without a driver
  double min_gap_m = 0.0;
  std::optional<double> t_fcw_s;       // first warning
  int fcw_onsets = 0;
  std::optional<double> t_last_s;      // the last cycle from which a warned driver avoids it
  bool avoidable_at_onset = true;      // a driver warned when the lead starts braking avoids it
  // t_last + one cycle - t_fcw: how long before the driver's last chance the warning came
  std::optional<double> lead_time_s;
};

inline EnvelopeCase evaluateCase(const Scenario& sc, const SpeedControllerConfig& cfg = {},
                                 const DriverModel& d = {}) {
  EnvelopeCase e;
  e.sc = sc;
  SpeedController ctl(cfg);
  Vehicles x{sc.gap0, sc.v0, sc.v0};
  e.min_gap_m = x.s;
  bool fcw_was = false;
  std::vector<std::pair<SpeedController, Vehicles>> states;  // at the start of each cycle
  for (int k = 0; k * kDtS < sc.duration_s; ++k) {
    const double t = k * kDtS;
    states.emplace_back(ctl, x);
    const ControlOutput out = ctl.step(cycleInput(t, x, sc.v_des));
    if (out.fcw.fcw && !fcw_was) {
      ++e.fcw_onsets;
      if (!e.t_fcw_s) e.t_fcw_s = t;
    }
    fcw_was = out.fcw.fcw;
    e.min_gap_m = std::min(e.min_gap_m, x.s);
    if (x.s <= 0.0) {
      e.collision = true;
      break;
    }
    if (x.v <= 0.0 && x.vl <= 0.0 && t > sc.t_brake) break;  // both at rest
    x.advance(out.u_mps2, sc.leadAccel(t));
  }
  if (!e.collision) return e;
  // The first cycle from which a warned driver can no longer avoid it.
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (!branchAvoids(sc, states[k].first, states[k].second, static_cast<int>(k), d)) break;
    e.t_last_s = k * kDtS;
  }
  e.avoidable_at_onset = e.t_last_s && *e.t_last_s >= sc.t_brake;
  if (e.t_fcw_s && e.t_last_s) e.lead_time_s = *e.t_last_s + kDtS - *e.t_fcw_s;
  return e;
}

// The grid of issue 12: lead decelerations -3..-9 m/s^2, speeds 10..35 m/s, initial gaps as
// time headways (1, 2 = the barrier's t_min, 3 s) plus s_min.
inline std::vector<Scenario> envelopeGrid() {
  std::vector<Scenario> grid;
  for (double decel : {-3.0, -4.0, -5.0, -6.0, -7.0, -8.0, -9.0}) {
    for (double v0 : {10.0, 15.0, 20.0, 25.0, 30.0, 35.0}) {
      for (double headway_s : {1.0, 2.0, 3.0}) {
        Scenario sc;
        sc.v0 = v0;
        sc.v_des = v0;
        sc.gap0 = headway_s * v0 + 15.0;
        sc.lead_decel = decel;
        grid.push_back(sc);
      }
    }
  }
  return grid;
}

}  // namespace point_mass
}  // namespace middleway_controller
