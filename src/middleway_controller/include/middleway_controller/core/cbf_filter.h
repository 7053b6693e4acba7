// Control barrier functions on the gap to the lead vehicle, and the final acceleration
// limits. ROS-free.
#pragma once

#include <limits>
#include <optional>
#include <string>

namespace middleway_controller {

struct CbfConfig {
  // Time-gap barrier h = s - (t_min v + s_min):
  //   u_tg = k/t_min (s - (t_min v + s_min)) + (v_l - v)/t_min
  double k = 0.1;
  double t_min_s = 2.0;
  double s_min_m = 15.0;
  // The deployment's second barrier (collision avoidance, h = s - s_min, second order):
  //   u_ca = (k1 + k2)(v_l - v) + k1 k2 (s - s_min)
  bool collision_barrier = true;
  double k1 = 0.5;
  double k2 = 0.5;
  // Stale lead handling (README.md "Hold back"): a lead measurement older than
  // lead_max_age_s is propagated to now assuming the lead brakes at lead_stale_decel_mps2,
  // and u_safe is then capped at 0 (no acceleration on stale information: hold back). A
  // stale "no lead" (or no lead message at all) also holds back.
  double lead_max_age_s = 0.5;
  double lead_stale_decel_mps2 = 3.5;
};

struct LeadMeasurement {
  bool present = false;      // false: the radar reports no lead (LEAD_DISTANCE 252)
  double gap_m = 0.0;
  double rel_speed_mps = 0.0;  // v_l - v
  double t_s = 0.0;          // stamp of the measurement
};

struct CbfResult {
  double u_safe_mps2 = std::numeric_limits<double>::infinity();  // min(u_barrier, hold back); +Inf: none
  double u_barrier_mps2 = std::numeric_limits<double>::infinity();  // min(u_tg, u_ca): the lead's barriers
  double u_tg_mps2 = std::numeric_limits<double>::infinity();
  double u_ca_mps2 = std::numeric_limits<double>::infinity();
  // The lead information is stale or was never received: no acceleration (u_safe <= 0). Its
  // own state, not the barrier acting on a lead (never counted as CBF mode).
  bool hold_back = false;
  std::string hold_back_reason;
  bool lead_used = false;    // a lead constrained u (fresh or propagated)
  bool lead_stale = false;
  double gap_m = std::numeric_limits<double>::quiet_NaN();     // as used (propagated when stale)
  double v_lead_mps = std::numeric_limits<double>::quiet_NaN();
};

class CbfFilter {
 public:
  explicit CbfFilter(CbfConfig config = {}) : config_(config) {}
  void setConfig(const CbfConfig& config) { config_ = config; }
  const CbfConfig& config() const { return config_; }

  // The barrier's acceleration bound at ego speed v for a lead at gap s with speed v_l.
  double timeGapBound(double gap_m, double v_ego_mps, double v_lead_mps) const;
  double collisionBound(double gap_m, double v_ego_mps, double v_lead_mps) const;

  // u_safe at t_now_s for the latest lead measurement (none: never received).
  CbfResult evaluate(double t_now_s, double v_ego_mps, const std::optional<LeadMeasurement>& lead) const;

 private:
  CbfConfig config_;
};

struct AccelLimitConfig {
  double accel_min_mps2 = -3.5;  // the vehicle's limits (TSS2 ACC_CONTROL)
  double accel_max_mps2 = 2.0;
  double jerk_limit_mps3 = 5.0;  // |du/dt| bound; <= 0 disables
  // When the barrier is what lowers u, it may brake faster than the jerk limit allows
  // (comfort never delays a safety response). Clamp limits still apply.
  bool barrier_bypasses_jerk_limit = true;
  double max_step_s = 1.0;       // longer gaps restart the jerk limiter
};

class AccelLimiter {
 public:
  explicit AccelLimiter(AccelLimitConfig config = {}) : config_(config) {}
  void setConfig(const AccelLimitConfig& config) { config_ = config; }
  double apply(double t_s, double u_request_mps2, bool barrier_active);
  void reset(std::optional<double> u_mps2 = std::nullopt) { last_u_mps2_ = u_mps2; last_t_s_.reset(); }

 private:
  AccelLimitConfig config_;
  std::optional<double> last_t_s_;
  std::optional<double> last_u_mps2_;
};

}  // namespace middleway_controller
