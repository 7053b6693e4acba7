#include "middleway_sim/core/longitudinal_dynamics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace middleway_sim {

LongitudinalDynamics::LongitudinalDynamics(const DynamicsParams& params) : params_(params) {
  if (!(params_.actuator_lag_s > 0.0) || !(params_.accel_max_mps2 > 0.0) ||
      !(params_.accel_min_mps2 < 0.0) || params_.rolling_drag_mps2 < 0.0 ||
      params_.aero_drag_per_m < 0.0) {
    throw std::invalid_argument("DynamicsParams: lag > 0, accel_max > 0 > accel_min, drag >= 0");
  }
}

void LongitudinalDynamics::reset(double position_m, double speed_mps) {
  position_m_ = position_m;
  speed_mps_ = std::max(0.0, speed_mps);
  actuator_mps2_ = 0.0;
  accel_mps2_ = 0.0;
}

double LongitudinalDynamics::drag_mps2(double speed_mps) const {
  if (speed_mps <= 0.0) return 0.0;  // drag only opposes motion
  return params_.rolling_drag_mps2 + params_.aero_drag_per_m * speed_mps * speed_mps;
}

void LongitudinalDynamics::step(double accel_request_mps2, double dt_s) {
  advance(accel_request_mps2, params_.accel_min_mps2, dt_s);
}

void LongitudinalDynamics::step_manual(double accel_request_mps2, double dt_s) {
  advance(accel_request_mps2, std::min(params_.driver_brake_min_mps2, params_.accel_min_mps2), dt_s);
}

void LongitudinalDynamics::advance(double accel_request_mps2, double min_mps2, double dt_s) {
  if (!(dt_s > 0.0)) return;
  double request = accel_request_mps2;
  if (!std::isfinite(request)) request = 0.0;
  request = std::clamp(request, min_mps2, params_.accel_max_mps2);
  // Exact discretisation of the first-order lag over dt.
  const double alpha = 1.0 - std::exp(-dt_s / params_.actuator_lag_s);
  actuator_mps2_ += alpha * (request - actuator_mps2_);

  double net = actuator_mps2_ - drag_mps2(speed_mps_);
  if (speed_mps_ <= 0.0 && net <= 0.0) {  // standing still: brakes hold, no reversing
    accel_mps2_ = 0.0;
    return;
  }
  double v_next = speed_mps_ + net * dt_s;
  if (v_next < 0.0) {
    // Stops within the step: travel only until standstill.
    const double t_stop = speed_mps_ / -net;
    position_m_ += 0.5 * speed_mps_ * t_stop;
    accel_mps2_ = -speed_mps_ / dt_s;
    speed_mps_ = 0.0;
    return;
  }
  position_m_ += 0.5 * (speed_mps_ + v_next) * dt_s;
  accel_mps2_ = net;
  speed_mps_ = v_next;
}

}  // namespace middleway_sim
