// Time-based rate limiter on the speed setpoint. ROS-free; time from message stamps.
#pragma once

#include <optional>

namespace middleway_controller {

struct SpeedRampConfig {
  double rate_up_mps2 = 1.5;    // deployed ramp: +1.5 m/s^2
  double rate_down_mps2 = 2.0;  // deployed ramp: -2.0 m/s^2 (a positive magnitude)
  // A gap in time longer than this (or time going back) restarts the ramp from the current
  // speed: after a pause we do not jump by rate * gap.
  double max_step_s = 1.0;
};

class SpeedRamp {
 public:
  explicit SpeedRamp(SpeedRampConfig config = {}) : config_(config) {}
  void setConfig(const SpeedRampConfig& config) { config_ = config; }

  // One step at t_s. While disengaged the ramp follows the current speed; on engagement it
  // restarts from the current speed and then moves towards v_target at the limited rates.
  double update(double t_s, double v_target_mps, double v_ego_mps, bool engaged);

  void reset() { last_t_s_.reset(); v_ramp_mps_.reset(); was_engaged_ = false; }
  std::optional<double> value() const { return v_ramp_mps_; }

 private:
  SpeedRampConfig config_;
  std::optional<double> last_t_s_;
  std::optional<double> v_ramp_mps_;
  bool was_engaged_ = false;
};

}  // namespace middleway_controller
