// The summary of one simulated drive (the `--summary` JSON of `drive`), accumulated from the
// simulator's ground truth and the controller's /middleway/state. Definitions:
//  mode_share          share of engaged controller time per mode (cbf, vsl, middleway, normal),
//                      each /middleway/state sample weighted by the time to the next one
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

class DriveSummary {
 public:
  // Ground truth of one simulation step of length dt_s.
  void add_truth(double t_s, double dt_s, bool engaged, double ego_speed_mps, double ego_accel_mps2,
                 bool lead_present, double gap_m, bool collision_started, double posted_limit_mph);
  // One /middleway/state sample. mode: 0 disengaged, 1 normal, 2 vsl, 3 middleway, 4 cbf.
  void add_controller(double t_s, bool engaged, int mode, double v_ego_mps, bool v_pr_valid,
                      double v_pr_mps);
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
  bool have_ctrl_ = false;
  double last_ctrl_t_ = 0;
  bool last_engaged_ = false;
  int last_mode_ = 0;
  double last_deficit_ = 0;
  bool last_pr_valid_ = false;
  std::map<int, double> mode_s_;
  std::vector<double> deficits_;
  double below_10mph_s_ = 0;
};

double percentile(std::vector<double> values, double p);

}  // namespace middleway_sim
