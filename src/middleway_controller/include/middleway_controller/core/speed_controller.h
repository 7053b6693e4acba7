// The control cycle after the speed selector: ramp -> P (clamped) -> barrier min -> low-speed
// rules -> clamp/jerk, the final mode (CBF overrides the selector's mode) and the
// forward-collision warning. ROS-free.
#pragma once

#include <optional>
#include <string>

#include <middleway_common/param_check.h>

#include "middleway_controller/core/cbf_filter.h"
#include "middleway_controller/core/forward_collision_warning.h"
#include "middleway_controller/core/input_freshness.h"
#include "middleway_controller/core/speed_ramp.h"
#include "middleway_controller/core/speed_selector.h"

namespace middleway_controller {

// u_nom = kp (v_ramp - v)
inline double nominalAccel(double kp, double v_ramp_mps, double v_ego_mps) { return kp * (v_ramp_mps - v_ego_mps); }

// At a stop and when starting off (README.md "Low speed").
struct LowSpeedConfig {
  // At or below this speed the car is stopped: while nothing asks to move, the command holds
  // the brake at standstill_hold_mps2 (more than an automatic's creep plus a 5 % grade,
  // ~0.8 m/s^2), so the car does not roll.
  double standstill_speed_mps = 0.3;
  double standstill_hold_mps2 = -1.0;
  // Starting off from a stop, the nominal command is never negative (no braking while the
  // P controller and ramp settle) until this speed; the barrier still brakes when it must.
  double start_done_speed_mps = 3.0;
};

struct SpeedControllerConfig {
  double kp = 0.8;
  // The nominal (P) command's clamp: the deployment's effective [-3.0, 1.5] (its P
  // controller's saturation, also panda's default Toyota limits), for comfort. The barrier
  // may use the car's full authority (limits: [-3.5, 2.0], ISO 15622 / openpilot).
  double nominal_accel_min_mps2 = -3.0;
  double nominal_accel_max_mps2 = 1.5;
  SpeedRampConfig ramp;
  CbfConfig cbf;
  AccelLimitConfig limits;
  LowSpeedConfig low_speed;
  FcwConfig fcw;
  // ROS layer: an ego speed older than this gives no command; the stale-ego watchdog's rate.
  double max_ego_age_s = 0.2;
  double watchdog_rate_hz = 10.0;

  middleway::ParamCheck validate() const;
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
  double u_nom_mps2 = 0.0;  // after the nominal clamp
  double u_mps2 = 0.0;      // after min(u_nom, u_safe), the low-speed rules, clamp and jerk limit
  CbfResult cbf;
  bool standstill_hold = false;  // stopped: holding the brake
  bool starting_off = false;     // leaving a stop: no nominal braking
  FcwOutput fcw;
};

// The cycle's outputs into a state record with the fields of MiddlewayState: the one copy, for
// the controller nodelet (the message) and MiddlewayPipeline (its result struct).
template <class State>
void copyControlOutput(const ControlOutput& out, State& s) {
  s.mode = static_cast<decltype(s.mode)>(out.mode);
  s.v_ramp_mps = out.v_ramp_mps;
  s.u_nom_mps2 = out.u_nom_mps2;
  s.u_safe_mps2 = out.cbf.u_safe_mps2;
  s.u_tg_mps2 = out.cbf.u_tg_mps2;
  s.u_ca_mps2 = out.cbf.u_ca_mps2;
  s.u_mps2 = out.u_mps2;
  s.lead_valid = out.cbf.lead_used;
  s.lead_stale_propagated = out.cbf.lead_used && out.cbf.lead_stale;
  s.gap_m = out.cbf.gap_m;
  s.v_lead_mps = out.cbf.v_lead_mps;
  s.hold_back = out.cbf.hold_back;
  s.hold_back_reason = out.cbf.hold_back_reason;
  s.fcw = out.fcw.fcw;
  s.fcw_reason = out.fcw.reason;
}

class SpeedController {
 public:
  explicit SpeedController(SpeedControllerConfig config = {});
  void setConfig(const SpeedControllerConfig& config);
  const SpeedControllerConfig& config() const { return config_; }
  ControlOutput step(const ControlInput& in);
  void reset();
  const ForwardCollisionWarning& fcw() const { return fcw_; }

 private:
  SpeedControllerConfig config_;
  SpeedRamp ramp_;
  CbfFilter cbf_;
  AccelLimiter limiter_;
  ForwardCollisionWarning fcw_;
  bool was_engaged_ = false;
  bool holding_ = false;
  bool starting_ = false;
};

}  // namespace middleway_controller
