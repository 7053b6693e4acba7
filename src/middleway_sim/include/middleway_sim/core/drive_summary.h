// The summary of one simulated drive (the `--summary` JSON of `drive`), accumulated from the
// simulator's ground truth and the controller's /middleway/state. Definitions:
//  mode_share          share of engaged controller time per mode (cbf, vsl, middleway, normal,
//                      hold_back), each /middleway/state sample weighted by the time to the
//                      next one; the controller's own rule (CBF: u_safe < u_nom). hold_back
//                      (lead information stale or never received: do not accelerate) is its
//                      own state, never counted as CBF, whatever mode the sample carries
//  mode_share_paper_rule  the paper's figure rule over engaged time with a valid posted limit
//                      v_gr (the controller's v_vsl_mps): v_ego < v_gr - tol is cbf, within tol
//                      of v_gr is vsl, above v_gr + tol is middleway; tol is
//                      paper_rule_tolerance_mps (MiddlewayState.PAPER_RULE_TOLERANCE_MPS);
//                      paper_rule_s is the time it covers
//  collisions          gap to the ego-lane leader reaching 0 (rising edges)
//  min_gap_m           smallest bumper-to-bumper gap to the leader (whole drive)
//  min_time_headway_s  smallest gap / ego speed while the ego moves faster than 1 m/s
//  accel_min/max_mps2  realised ego acceleration while engaged
//  jerk_p99_mps3       99th percentile of |jerk| while engaged, jerk from the realised
//                      acceleration sampled every 0.1 s
//  prevailing_deficit_mean/p95_mps  v_pr - v_ego over samples with v_pr valid
//  time_10mph_below_prevailing_s    time with v_pr valid and v_pr - v_ego > 10 mph
//  vsl_compliance_share             share of engaged time under a posted limit with
//                                   v_ego <= the limit (truth: the derived schedule)
//  engaged_s, duration_s            engaged (cruise active) time, simulated time
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace middleway_sim {

// One /middleway/state sample, the fields the summary reads.
struct ControllerSample {
  double t_s = 0.0;
  bool engaged = false;
  int mode = 0;  // MiddlewayState.mode: 0 disengaged, 1 normal, 2 vsl, 3 middleway, 4 cbf
  double v_ego_mps = 0.0;
  bool v_pr_valid = false;
  double v_pr_mps = 0.0;
  bool vsl_valid = false;
  double v_vsl_mps = 0.0;
  bool hold_back = false;
};

class DriveSummary {
 public:
  // The paper rule's tolerance comes from the message (the ROS layer passes
  // MiddlewayState::PAPER_RULE_TOLERANCE_MPS): one definition of the number.
  explicit DriveSummary(double paper_rule_tolerance_mps);
  // Ground truth of one simulation step of length dt_s.
  void add_truth(double t_s, double dt_s, bool engaged, double ego_speed_mps, double ego_accel_mps2,
                 bool lead_present, double gap_m, bool collision_started, double posted_limit_mph);
  void add_controller(const ControllerSample& sample);
  nlohmann::json to_json() const;

 private:
  double duration_s_ = 0, engaged_s_ = 0;
  unsigned collisions_ = 0;
  double min_gap_m_ = 1e18, min_headway_s_ = 1e18;
  double accel_min_ = 1e18, accel_max_ = -1e18;
  double posted_s_ = 0, compliant_s_ = 0;
  std::vector<double> jerk_;
  double last_jerk_t_ = -1e18, last_jerk_accel_ = 0;
  bool have_jerk_ = false;
  // Controller samples.
  double paper_tol_mps_;
  bool have_ctrl_ = false;
  ControllerSample last_;
  std::map<std::string, double> mode_s_, paper_s_;
  std::vector<double> deficits_;
  double below_10mph_s_ = 0;
};

double percentile(std::vector<double> values, double p);

}  // namespace middleway_sim
