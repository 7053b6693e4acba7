#include "middleway_controller/core/speed_selector.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace middleway_controller {

const char* modeName(Mode mode) {
  switch (mode) {
    case Mode::kDisengaged: return "Disengaged";
    case Mode::kNormal: return "Normal";
    case Mode::kVsl: return "VSL";
    case Mode::kMiddleway: return "Middleway";
    case Mode::kCbf: return "CBF";
  }
  return "Unknown";
}

double SpeedSelector::offsetFor(DriveMode mode) const {
  switch (mode) {
    case DriveMode::kSport: return config_.offset_sport_mps;
    case DriveMode::kEco: return config_.offset_eco_mps;
    case DriveMode::kNormal: break;
  }
  return config_.offset_normal_mps;
}

double SpeedSelector::middlewaySpeed(std::optional<double> v_pr_mps, double v_offset_mps, double v_vsl_mps,
                                     double v_max_mps) {
  const double v_pr = v_pr_mps.value_or(0.0);
  return std::min(std::max(v_pr - v_offset_mps, v_vsl_mps), v_max_mps);
}

SpeedSelection SpeedSelector::select(const SpeedSelectorInput& in) const {
  SpeedSelection out;
  out.v_offset_mps = offsetFor(in.drive_mode);
  out.v_mid_mps = std::numeric_limits<double>::quiet_NaN();
  if (!in.engaged) {
    out.mode = Mode::kDisengaged;
    out.v_des_mps = in.v_ego_mps;
    return out;
  }
  if (!in.v_vsl_mps) {
    out.mode = Mode::kNormal;
    out.v_des_mps = std::min(in.v_set_mps, config_.v_cap_mps);
    return out;
  }
  out.v_mid_mps = middlewaySpeed(in.v_pr_mps, out.v_offset_mps, *in.v_vsl_mps, in.v_set_mps);
  const bool traffic_above_limit = in.v_pr_mps && (*in.v_pr_mps - out.v_offset_mps > *in.v_vsl_mps);
  out.mode = traffic_above_limit ? Mode::kMiddleway : Mode::kVsl;
  out.v_des_mps = std::min(out.v_mid_mps, config_.v_cap_mps);
  return out;
}

}  // namespace middleway_controller
