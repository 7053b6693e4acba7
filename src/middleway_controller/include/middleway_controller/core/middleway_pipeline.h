// The whole middleway chain for one vehicle, ROS-free: exactly what the three nodelets run
// (estimator_nodelet, selector_nodelet, controller_nodelet), in their order and with their
// stale-input rules, as one object fed by the same inputs. Used by the SUMO study (one per
// controlled vehicle) and by the test that compares it with the nodelet chain on the bags.
//
// Time: every input carries its stamp t_s; the cycle (one per ego-speed sample, as in the
// selector) also takes now_s, the time the nodelets would read from ros::Time::now() (sim
// time; in a simulator and in replay it equals the ego stamp, the default).
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "middleway_controller/core/prevailing_speed_estimator.h"
#include "middleway_controller/core/speed_controller.h"
#include "middleway_controller/core/speed_selector.h"

namespace middleway_controller {

// The nodelets' parameters: the three core structs the nodelets read (core/params.h tables),
// with their defaults and nothing else, so a default lives in one place. The freshness limits
// are theirs too: estimator.max_ego_age_s (ego speed at the radar stamp),
// selector.max_{cruise,radar,vsl}_age_s, controller.max_ego_age_s (no command when older).
struct MiddlewayPipelineConfig {
  PrevailingSpeedConfig estimator;
  SpeedSelectorConfig selector;
  SpeedControllerConfig controller;
  // The three structs' range checks, parameter names prefixed with the nodelet's.
  middleway::ParamCheck validate() const;
  // Sets the parameters named "<nodelet>/<parameter>" as in config/middleway.yaml
  // (prevailing_speed_estimator/, speed_selector/, speed_controller/), e.g.
  // {"speed_controller/cbf_t_min_s", 1.0}: a design variant for the many-vehicle studies.
  // Refuses a name no nodelet has and a value not of its kind; then validate()s the result.
  // On failure the config may be partly changed: use it only when the check is ok.
  middleway::ParamCheck applyOverrides(const std::map<std::string, double>& values);
};

struct CruiseInput {
  double t_s = 0.0;
  bool controls_allowed = false;
  double set_speed_mps = 0.0;
};

struct VslInput {
  double t_s = 0.0;
  bool valid = false;
  bool in_corridor = false;
  double posted_limit_mps = std::numeric_limits<double>::quiet_NaN();
};

struct LeadInput {
  double t_s = 0.0;
  bool valid = false;          // false: no lead (LEAD_DISTANCE 252)
  double distance_m = 0.0;
  double rel_speed_mps = 0.0;  // v_l - v
};

// One cycle's values: the fields of middleway_controller/MiddlewayState that the laws set.
struct PipelineState {
  double t_s = 0.0;
  Mode mode = Mode::kDisengaged;
  bool engaged = false;
  DriveMode drive_mode = DriveMode::kNormal;
  double v_ego_mps = 0.0;
  bool v_pr_valid = false;
  double v_pr_mps = 0.0;  // 0 when none (as in the paper)
  std::uint32_t num_observations = 0;
  bool vsl_valid = false;
  double v_vsl_mps = std::numeric_limits<double>::quiet_NaN();
  double v_set_mps = 0.0;
  double v_offset_mps = 0.0;
  double v_mid_mps = std::numeric_limits<double>::quiet_NaN();
  double v_des_mps = 0.0;
  double v_ramp_mps = std::numeric_limits<double>::quiet_NaN();
  double u_nom_mps2 = std::numeric_limits<double>::quiet_NaN();
  double u_safe_mps2 = std::numeric_limits<double>::quiet_NaN();
  double u_tg_mps2 = std::numeric_limits<double>::quiet_NaN();
  double u_ca_mps2 = std::numeric_limits<double>::quiet_NaN();
  double u_mps2 = std::numeric_limits<double>::quiet_NaN();
  bool lead_valid = false;
  bool lead_stale_propagated = false;
  double gap_m = std::numeric_limits<double>::quiet_NaN();
  double v_lead_mps = std::numeric_limits<double>::quiet_NaN();
  double lead_age_s = std::numeric_limits<double>::quiet_NaN();
  bool stale_ego = false;
  bool stale_cruise = false;
  bool stale_radar = false;
  bool stale_vsl = false;
  bool stale_lead = false;
  bool command_published = false;  // false: no command this cycle (u_mps2 still shows the law's value)
  std::uint64_t rejected_nonfinite = 0;
  // Forward-collision warning (ForwardCollisionWarning, issue 12): also the command's fcw flag
  // (AccelCommand.fcw, the car's chime) when command_published.
  bool fcw = false;
  std::string fcw_reason;  // empty when no warning
  double fcw_ttc_s = -1.0; // time to contact under maximum ACC braking (< 0: none predicted)
  // Lead information stale or never received: no acceleration (its own state, not CBF mode).
  bool hold_back = false;
  std::string hold_back_reason;  // empty when not holding back
  // Low speed (README.md "Low speed"): stopped, holding the brake / leaving a stop.
  bool standstill_hold = false;
  bool starting_off = false;
};

class MiddlewayPipeline {
 public:
  explicit MiddlewayPipeline(MiddlewayPipelineConfig config = {});
  void setConfig(const MiddlewayPipelineConfig& config);
  const MiddlewayPipelineConfig& config() const { return config_; }

  // /car/cruise, /vsl/state, /car/lead: stored (non-finite ones rejected and counted, as the
  // nodelets do). Returns false when rejected.
  bool addCruise(const CruiseInput& in);
  bool addVsl(const VslInput& in);
  bool addLead(const LeadInput& in);

  // /car/radar/tracks: one radar cycle through the estimator (ego speed at the radar stamp
  // from the ego samples so far); the result is what the selector reads next.
  PrevailingSpeedEstimate addRadarCycle(double t_s, const std::vector<RadarTrackObservation>& tracks);

  // /car/state: the estimator's ego history, then one selector + controller cycle.
  // Returns none when the sample is rejected (non-finite), as the selector publishes nothing.
  std::optional<PipelineState> addVehicleState(double t_s, double v_ego_mps, DriveMode drive_mode);
  std::optional<PipelineState> addVehicleState(double t_s, double v_ego_mps, DriveMode drive_mode, double now_s);

  // The controller's watchdog at now_s: when the ego speed is stale (and now_s != 0) it resets
  // the controller and returns the Disengaged state the nodelet publishes; else none.
  std::optional<PipelineState> watchdog(double now_s);

  void reset();
  std::uint64_t rejectedNonFinite() const;

 private:
  MiddlewayPipelineConfig config_;
  // estimator nodelet
  PrevailingSpeedEstimator estimator_;
  EgoSpeedHistory ego_history_;
  std::uint64_t estimator_rejected_ = 0;
  // selector nodelet
  SpeedSelector selector_;
  InputFreshness cruise_fresh_, radar_fresh_, vsl_fresh_;
  std::optional<CruiseInput> cruise_;
  std::optional<VslInput> vsl_;
  struct Prevailing {
    bool valid = false;
    double v_pr_mps = 0.0;
    std::uint32_t num_observations = 0;
    std::uint64_t rejected_nonfinite = 0;
  };
  std::optional<Prevailing> pr_;
  std::uint64_t selector_rejected_ = 0;
  // controller nodelet
  SpeedController controller_;
  InputFreshness ego_fresh_;
  std::optional<LeadMeasurement> lead_;
  std::optional<PipelineState> last_setpoint_;
  std::uint64_t controller_rejected_ = 0;
};

}  // namespace middleway_controller
