// The control cycle after the speed selector: ramp -> P -> barrier min -> clamp/jerk, and
// the final mode (CBF overrides the selector's mode). ROS-free.
#pragma once

#include <optional>

#include "middleway_controller/core/cbf_filter.h"
#include "middleway_controller/core/speed_ramp.h"
#include "middleway_controller/core/speed_selector.h"

namespace middleway_controller {

// u_nom = kp (v_ramp - v)
inline double nominalAccel(double kp, double v_ramp_mps, double v_ego_mps) { return kp * (v_ramp_mps - v_ego_mps); }

struct SpeedControllerConfig {
  double kp = 0.8;
  SpeedRampConfig ramp;
  CbfConfig cbf;
  AccelLimitConfig limits;
};

struct ControlInput {
  double t_s = 0.0;
  bool engaged = false;
  double v_ego_mps = 0.0;
  double v_des_mps = 0.0;
  Mode selector_mode = Mode::kDisengaged;
  std::optional<LeadMeasurement> lead;  // latest lead message, none if never received
};

struct ControlOutput {
  Mode mode = Mode::kDisengaged;
  double v_ramp_mps = 0.0;
  double u_nom_mps2 = 0.0;
  double u_mps2 = 0.0;     // after min(u_nom, u_safe), clamp and jerk limit
  CbfResult cbf;
};

class SpeedController {
 public:
  explicit SpeedController(SpeedControllerConfig config = {});
  void setConfig(const SpeedControllerConfig& config);
  const SpeedControllerConfig& config() const { return config_; }
  ControlOutput step(const ControlInput& in);
  void reset();

 private:
  SpeedControllerConfig config_;
  SpeedRamp ramp_;
  CbfFilter cbf_;
  AccelLimiter limiter_;
  bool was_engaged_ = false;
};

// Age check of one input by message time: stale when never seen, older than max_age_s, or
// stamped in the future by more than max_age_s (a clock jump).
class InputFreshness {
 public:
  explicit InputFreshness(double max_age_s = 0.5) : max_age_s_(max_age_s) {}
  void setMaxAge(double max_age_s) { max_age_s_ = max_age_s; }
  void mark(double stamp_s) { last_s_ = stamp_s; }
  void clear() { last_s_.reset(); }
  bool stale(double t_now_s) const {
    if (!last_s_) return true;
    const double age_s = t_now_s - *last_s_;
    return !(age_s <= max_age_s_ && age_s >= -max_age_s_);
  }
  std::optional<double> lastStamp() const { return last_s_; }

 private:
  double max_age_s_;
  std::optional<double> last_s_;
};

}  // namespace middleway_controller
