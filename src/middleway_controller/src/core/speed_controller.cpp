#include "middleway_controller/core/speed_controller.h"

#include <cmath>

namespace middleway_controller {

SpeedController::SpeedController(SpeedControllerConfig config)
    : config_(config), ramp_(config.ramp), cbf_(config.cbf), limiter_(config.limits) {}

void SpeedController::setConfig(const SpeedControllerConfig& config) {
  config_ = config;
  ramp_.setConfig(config.ramp);
  cbf_.setConfig(config.cbf);
  limiter_.setConfig(config.limits);
}

void SpeedController::reset() {
  ramp_.reset();
  limiter_.reset();
  was_engaged_ = false;
}

ControlOutput SpeedController::step(const ControlInput& in) {
  ControlOutput out;
  if (in.engaged && !was_engaged_) limiter_.reset(0.0);  // hand-over starts from zero accel
  was_engaged_ = in.engaged;
  out.v_ramp_mps = ramp_.update(in.t_s, in.v_des_mps, in.v_ego_mps, in.engaged);
  out.u_nom_mps2 = nominalAccel(config_.kp, out.v_ramp_mps, in.v_ego_mps);
  out.cbf = cbf_.evaluate(in.t_s, in.v_ego_mps, in.lead);
  const bool barrier_active = out.cbf.u_safe_mps2 < out.u_nom_mps2;
  const double u_request = barrier_active ? out.cbf.u_safe_mps2 : out.u_nom_mps2;
  out.u_mps2 = limiter_.apply(in.t_s, u_request, barrier_active);
  out.mode = (in.engaged && barrier_active) ? Mode::kCbf : in.selector_mode;
  return out;
}

}  // namespace middleway_controller
