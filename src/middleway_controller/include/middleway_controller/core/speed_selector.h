// The speed multiplexer and the middleway law. ROS-free.
#pragma once

#include <cstdint>
#include <optional>

#include <can_to_ros/core/drive_mode.h>
#include <middleway_common/param_check.h>

namespace middleway_controller {

// The controller's mode: the one definition. Values are middleway_controller/MiddlewayState
// MODE_* (static_asserted in the ROS layer); modeName() gives the published mode_name.
enum class Mode : std::uint8_t { kDisengaged = 0, kNormal = 1, kVsl = 2, kMiddleway = 3, kCbf = 4 };
const char* modeName(Mode mode);

using can_to_ros::DriveMode;  // the workspace's one DriveMode (can_to_ros/core/drive_mode.h)

struct SpeedSelectorConfig {
  double offset_sport_mps = 2.0;
  double offset_normal_mps = 4.0;
  double offset_eco_mps = 6.0;
  double v_cap_mps = 32.0;  // absolute cap on any engaged setpoint (deployment: 32 m/s)
  // ROS layer: inputs older than these are stale (README.md "Watchdog").
  double max_cruise_age_s = 0.5;  // treated as disengaged, no command
  double max_radar_age_s = 0.5;   // v_pr none
  double max_vsl_age_s = 3.0;     // no valid VSL: the driver's set speed

  middleway::ParamCheck validate() const;
};

struct SpeedSelectorInput {
  bool engaged = false;
  double v_ego_mps = 0.0;
  double v_set_mps = 0.0;              // the driver's set speed (v_max)
  DriveMode drive_mode = DriveMode::kNormal;
  std::optional<double> v_vsl_mps;     // none: outside the corridor, invalid or stale VSL
  std::optional<double> v_pr_mps;      // none: too few observations or stale radar
};

struct SpeedSelection {
  Mode mode = Mode::kDisengaged;       // before the barrier (CBF is decided by the controller)
  double v_offset_mps = 0.0;
  double v_mid_mps = 0.0;              // NaN when there is no valid VSL
  double v_des_mps = 0.0;
};

class SpeedSelector {
 public:
  explicit SpeedSelector(SpeedSelectorConfig config = {}) : config_(config) {}
  void setConfig(const SpeedSelectorConfig& config) { config_ = config; }
  const SpeedSelectorConfig& config() const { return config_; }

  double offsetFor(DriveMode mode) const;

  // v_mid = min(max(v_pr - v_offset, v_vsl), v_max); v_pr none counts as 0 (as in the paper).
  static double middlewaySpeed(std::optional<double> v_pr_mps, double v_offset_mps, double v_vsl_mps,
                               double v_max_mps);

  // The multiplexer:
  //   disengaged                 -> current speed (smooth hand-over), Disengaged
  //   engaged, no valid VSL      -> driver's set speed, Normal
  //   engaged, valid VSL         -> v_mid; Middleway when v_pr - v_offset > v_vsl, else VSL
  // Every engaged setpoint is capped at v_cap_mps.
  SpeedSelection select(const SpeedSelectorInput& in) const;

 private:
  SpeedSelectorConfig config_;
};

}  // namespace middleway_controller
