#include "middleway_controller/core/speed_controller.h"

#include <algorithm>
#include <cmath>

namespace middleway_controller {

SpeedController::SpeedController(SpeedControllerConfig config)
    : config_(config), ramp_(config.ramp), cbf_(config.cbf), limiter_(config.limits), fcw_(config.fcw) {}

void SpeedController::setConfig(const SpeedControllerConfig& config) {
  config_ = config;
  ramp_.setConfig(config.ramp);
  cbf_.setConfig(config.cbf);
  limiter_.setConfig(config.limits);
  fcw_.setConfig(config.fcw);
}

void SpeedController::reset() {
  ramp_.reset();
  limiter_.reset();
  fcw_.reset();
  was_engaged_ = false;
  holding_ = starting_ = false;
}

ControlOutput SpeedController::step(const ControlInput& in) {
  const SpeedControllerConfig& c = config_;
  ControlOutput out;
  if (in.engaged && !was_engaged_) limiter_.reset(0.0);  // hand-over starts from zero accel
  was_engaged_ = in.engaged;
  out.v_ramp_mps = ramp_.update(in.t_s, in.v_des_mps, in.v_ego_mps, in.engaged);
  out.u_nom_mps2 = std::clamp(nominalAccel(c.kp, out.v_ramp_mps, in.v_ego_mps), c.nominal_accel_min_mps2,
                              c.nominal_accel_max_mps2);
  out.cbf = cbf_.evaluate(in.t_s, in.v_ego_mps, in.lead);
  // CBF mode: a lead's barrier is below the nominal. Holding back alone is not CBF.
  const bool barrier_active = out.cbf.u_barrier_mps2 < out.u_nom_mps2;
  const bool limited = out.cbf.u_safe_mps2 < out.u_nom_mps2;  // barrier or hold back
  double u_request = limited ? out.cbf.u_safe_mps2 : out.u_nom_mps2;

  if (!in.engaged) {
    holding_ = starting_ = false;
  } else {
    const bool stopped = in.v_ego_mps <= c.low_speed.standstill_speed_mps;
    if (stopped && u_request <= 0.0) {
      holding_ = true;
      starting_ = false;
    } else if (stopped && u_request > 0.0) {
      // Leaving the stop: release the brake at once rather than ramping out of the hold.
      if (holding_) limiter_.reset(0.0);
      holding_ = false;
      starting_ = true;
    }
    if (starting_ && in.v_ego_mps > c.low_speed.start_done_speed_mps) starting_ = false;
    if (holding_) u_request = std::min(u_request, c.low_speed.standstill_hold_mps2);
    if (starting_ && !limited) u_request = std::max(u_request, 0.0);
  }
  out.standstill_hold = holding_;
  out.starting_off = starting_;
  out.u_mps2 = limiter_.apply(in.t_s, u_request, limited || holding_);
  out.mode = (in.engaged && barrier_active) ? Mode::kCbf : in.selector_mode;

  FcwInput f;
  f.t_s = in.t_s;
  f.engaged = in.engaged;
  f.v_ego_mps = in.v_ego_mps;
  f.lead_fresh = out.cbf.lead_used && !out.cbf.lead_stale;
  f.gap_m = out.cbf.gap_m;
  f.v_lead_mps = out.cbf.v_lead_mps;
  f.u_barrier_mps2 = out.cbf.u_barrier_mps2;
  f.authority_mps2 = c.limits.accel_min_mps2;
  out.fcw = fcw_.update(f);
  return out;
}

}  // namespace middleway_controller
