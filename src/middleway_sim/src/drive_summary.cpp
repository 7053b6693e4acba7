#include "middleway_sim/drive_summary.h"

#include <algorithm>
#include <cmath>

#include "middleway_sim/units.h"

namespace middleway_sim {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * double(v.size() - 1);
  const size_t i = size_t(std::floor(pos));
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v.back();
}

void DriveSummary::add_truth(double t_s, double dt_s, bool engaged, double v, double a,
                             bool lead_present, double gap_m, bool collision_started,
                             double posted_mph) {
  duration_s_ += dt_s;
  if (collision_started) ++collisions_;
  if (lead_present) {
    min_gap_m_ = std::min(min_gap_m_, gap_m);
    if (v > 1.0) min_headway_s_ = std::min(min_headway_s_, std::max(0.0, gap_m) / v);
  }
  if (!engaged) {
    have_jerk_ = false;
    return;
  }
  engaged_s_ += dt_s;
  accel_min_ = std::min(accel_min_, a);
  accel_max_ = std::max(accel_max_, a);
  if (!have_jerk_) {
    have_jerk_ = true;
    last_jerk_t_ = t_s;
    last_jerk_accel_ = a;
  } else if (t_s - last_jerk_t_ >= 0.1 - 1e-9) {
    jerk_.push_back(std::abs(a - last_jerk_accel_) / (t_s - last_jerk_t_));
    last_jerk_t_ = t_s;
    last_jerk_accel_ = a;
  }
  if (std::isfinite(posted_mph)) {
    posted_s_ += dt_s;
    if (v <= mph_to_mps(posted_mph)) compliant_s_ += dt_s;
  }
}

void DriveSummary::add_controller(double t_s, bool engaged, int mode, double v_ego, bool pr_valid,
                                  double v_pr) {
  if (have_ctrl_) {
    const double dt = std::max(0.0, t_s - last_ctrl_t_);
    if (last_engaged_ && dt < 1.0) mode_s_[last_mode_] += dt;  // gaps over 1 s: no sample, no time
    if (last_pr_valid_ && dt < 1.0 && last_deficit_ > mph_to_mps(10.0)) below_10mph_s_ += dt;
  }
  have_ctrl_ = true;
  last_ctrl_t_ = t_s;
  last_engaged_ = engaged;
  last_mode_ = mode;
  last_pr_valid_ = pr_valid;
  last_deficit_ = v_pr - v_ego;
  if (pr_valid) deficits_.push_back(v_pr - v_ego);
}

nlohmann::json DriveSummary::to_json() const {
  using nlohmann::json;
  double total = 0;
  for (const auto& kv : mode_s_) total += kv.second;
  auto share = [&](int mode) {
    auto it = mode_s_.find(mode);
    return total > 0 && it != mode_s_.end() ? it->second / total : 0.0;
  };
  auto num = [](double v, bool have) { return have && std::isfinite(v) ? json(v) : json(nullptr); };
  double mean = 0;
  for (double d : deficits_) mean += d;
  if (!deficits_.empty()) mean /= double(deficits_.size());
  json j;
  j["mode_share"] = {{"cbf", share(4)}, {"vsl", share(2)}, {"middleway", share(3)}, {"normal", share(1)}};
  j["collisions"] = collisions_;
  j["min_gap_m"] = num(min_gap_m_, min_gap_m_ < 1e17);
  j["min_time_headway_s"] = num(min_headway_s_, min_headway_s_ < 1e17);
  j["accel_min_mps2"] = num(accel_min_, engaged_s_ > 0);
  j["accel_max_mps2"] = num(accel_max_, engaged_s_ > 0);
  j["jerk_p99_mps3"] = num(percentile(jerk_, 99.0), !jerk_.empty());
  j["prevailing_deficit_mean_mps"] = num(mean, !deficits_.empty());
  j["prevailing_deficit_p95_mps"] = num(percentile(deficits_, 95.0), !deficits_.empty());
  j["time_10mph_below_prevailing_s"] = below_10mph_s_;
  j["vsl_compliance_share"] = num(posted_s_ > 0 ? compliant_s_ / posted_s_ : 0.0, posted_s_ > 0);
  j["engaged_s"] = engaged_s_;
  j["duration_s"] = duration_s_;
  return j;
}

}  // namespace middleway_sim
