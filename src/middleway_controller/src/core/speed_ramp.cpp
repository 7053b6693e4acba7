#include "middleway_controller/core/speed_ramp.h"

#include <algorithm>

namespace middleway_controller {

double SpeedRamp::update(double t_s, double v_target_mps, double v_ego_mps, bool engaged) {
  const bool restart = !engaged || !was_engaged_ || !last_t_s_ || !v_ramp_mps_ || t_s < *last_t_s_ ||
                       t_s - *last_t_s_ > config_.max_step_s;
  if (restart) {
    v_ramp_mps_ = v_ego_mps;
  } else {
    const double dt_s = t_s - *last_t_s_;
    const double up = config_.rate_up_mps2 * dt_s;
    const double down = config_.rate_down_mps2 * dt_s;
    v_ramp_mps_ = std::clamp(v_target_mps, *v_ramp_mps_ - down, *v_ramp_mps_ + up);
  }
  was_engaged_ = engaged;
  last_t_s_ = t_s;
  return *v_ramp_mps_;
}

}  // namespace middleway_controller
