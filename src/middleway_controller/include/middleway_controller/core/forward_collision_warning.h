// Forward-collision warning / take-over request: tells the driver when the barrier cannot hold
// the gap with the car's ACC authority, or a vehicle cut in close ahead. The warning changes no
// command (the barrier keeps braking with the full authority); it is published on
// /middleway/state, /diagnostics (ERROR) and as AccelCommand.fcw for the car's chime. ROS-free.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>

namespace middleway_controller {

struct FcwConfig {
  // (1) time to collision under maximum ACC braking: the ego braking at the authority from now,
  // the lead keeping its estimated deceleration to rest; a contact sooner than this warns.
  // 6 s: every collision of the envelope grid warned >= 1 s before the driver's last chance
  // (README.md "Forward-collision warning"); 4 s leaves 0.7 s, 3 s misses three.
  double ttc_threshold_s = 6.0;
  // (2) demand: the barrier asks for less than the authority (accel_min_mps2) for this long.
  // 0 = off (the default): measured over the grid it warns in most cases that end without a
  // collision (a violated time gap is not a collision course), see README.md.
  double demand_persist_s = 0.0;
  // The lead's acceleration: least-squares slope of its speed over this window.
  double lead_accel_window_s = 0.5;
  // (3) cut-in (the deployment's disengager rule, here a warning): the gap dropped by more
  // than cut_in_gap_drop_m within cut_in_window_s while the barrier asks for less than
  // cut_in_demand_mps2.
  double cut_in_gap_drop_m = 5.0;
  double cut_in_window_s = 2.0;
  double cut_in_demand_mps2 = -2.5;
  // A warning stays on at least this long after its cause ended (one chime, no flicker).
  double hold_s = 2.0;
};

// Time of first contact (gap 0) when the ego brakes at a_ego (<= 0) and the lead at a_lead
// (<= 0), each until it stops; none when they never touch. Exact for constant decelerations.
std::optional<double> timeToContact(double gap_m, double v_ego_mps, double a_ego_mps2, double v_lead_mps,
                                    double a_lead_mps2);

struct FcwInput {
  double t_s = 0.0;
  bool engaged = false;
  double v_ego_mps = 0.0;
  // A fresh lead measurement this cycle (not propagated from a stale one); none otherwise.
  bool lead_fresh = false;
  double gap_m = 0.0;
  double v_lead_mps = 0.0;
  double u_barrier_mps2 = 0.0;  // the lead barriers' bound, min(u_tg, u_ca) (+Inf without lead)
  double authority_mps2 = -3.5; // the car's strongest ACC braking (the clamp's accel_min_mps2)
};

struct FcwOutput {
  bool fcw = false;
  std::string reason;  // empty when no warning
  double ttc_s = -1.0; // time to contact under maximum ACC braking (< 0: none predicted)
  double lead_accel_mps2 = 0.0;
};

class ForwardCollisionWarning {
 public:
  explicit ForwardCollisionWarning(FcwConfig config = {}) : config_(config) {}
  void setConfig(const FcwConfig& config) { config_ = config; }
  const FcwConfig& config() const { return config_; }
  FcwOutput update(const FcwInput& in);
  void reset();
  std::uint64_t warnings() const { return warnings_; }  // rising edges since start

 private:
  struct LeadSample {
    double t_s, gap_m, v_lead_mps, v_ego_mps;
  };
  double leadAccel(double t_now_s) const;

  FcwConfig config_;
  std::deque<LeadSample> speeds_;                 // one vehicle's samples (reset on a jump)
  std::deque<std::pair<double, double>> jumps_;   // (t_s, unexplained gap change) over cut_in_window_s
  bool had_lead_ = false;
  std::optional<double> demand_since_s_;
  std::optional<double> last_cause_s_;
  std::string last_reason_;
  bool active_ = false;
  std::uint64_t warnings_ = 0;
};

}  // namespace middleway_controller
