// validate() of the nodelets' config structs: the ranges of core/params.h and the rules
// across parameters. Used at start (a violation stops the node) and on dynamic_reconfigure
// (a violation refuses the change and keeps the old configuration).
#include "middleway_controller/core/params.h"

namespace middleway_controller {

middleway::ParamCheck PrevailingSpeedConfig::validate() const {
  middleway::ParamCheck check;
  ParamRangeCheck ranges(check);
  visitEstimatorParams(*this, ranges);
  check.require(!(validity.min_long_dist_m >= validity.max_long_dist_m),
                "min_long_dist_m (" + middleway::ParamCheck::format(validity.min_long_dist_m) +
                    ") must be below max_long_dist_m (" + middleway::ParamCheck::format(validity.max_long_dist_m) +
                    ")");
  return check;
}

middleway::ParamCheck SpeedSelectorConfig::validate() const {
  middleway::ParamCheck check;
  ParamRangeCheck ranges(check);
  visitSelectorParams(*this, ranges);
  return check;
}

middleway::ParamCheck SpeedControllerConfig::validate() const {
  using middleway::ParamCheck;
  ParamCheck check;
  ParamRangeCheck ranges(check);
  visitControllerParams(*this, ranges);
  const auto f = [](double v) { return ParamCheck::format(v); };
  check.require(limits.accel_min_mps2 < limits.accel_max_mps2,
                "accel_min_mps2 (" + f(limits.accel_min_mps2) + ") must be below accel_max_mps2 (" +
                    f(limits.accel_max_mps2) + ")");
  // The nominal clamp lies inside the car's: only the barrier may use the full authority.
  check.require(nominal_accel_min_mps2 >= limits.accel_min_mps2,
                "nominal_accel_min_mps2 (" + f(nominal_accel_min_mps2) + ") must be at or above accel_min_mps2 (" +
                    f(limits.accel_min_mps2) + ")");
  check.require(nominal_accel_max_mps2 <= limits.accel_max_mps2,
                "nominal_accel_max_mps2 (" + f(nominal_accel_max_mps2) + ") must be at or below accel_max_mps2 (" +
                    f(limits.accel_max_mps2) + ")");
  check.require(low_speed.standstill_hold_mps2 >= limits.accel_min_mps2,
                "standstill_hold_mps2 (" + f(low_speed.standstill_hold_mps2) +
                    ") must be at or above accel_min_mps2 (" + f(limits.accel_min_mps2) + ")");
  check.require(low_speed.start_done_speed_mps > low_speed.standstill_speed_mps,
                "start_done_speed_mps (" + f(low_speed.start_done_speed_mps) + ") must be above standstill_speed_mps (" +
                    f(low_speed.standstill_speed_mps) + ")");
  return check;
}

}  // namespace middleway_controller
