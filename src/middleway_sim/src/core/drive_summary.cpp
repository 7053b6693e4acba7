#include "middleway_sim/core/drive_summary.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "middleway_sim/core/units.h"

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

DriveSummary::DriveSummary(double paper_rule_tolerance_mps) : paper_tol_mps_(paper_rule_tolerance_mps) {
  if (!(paper_rule_tolerance_mps >= 0.0 && paper_rule_tolerance_mps < 5.0))
    throw std::invalid_argument("paper rule tolerance must be a finite number in [0, 5) m/s");
}

namespace {

const char* controller_mode(int mode) {
  switch (mode) {
    case 1: return "normal";
    case 2: return "vsl";
    case 3: return "middleway";
    case 4: return "cbf";
    default: return "disengaged";
  }
}

}  // namespace

void DriveSummary::add_controller(const ControllerSample& s) {
  if (have_ctrl_) {
    const double dt = std::max(0.0, s.t_s - last_.t_s);
    const bool counted = dt < 1.0;  // gaps over 1 s: no sample, no time
    if (last_.engaged && counted) {
      mode_s_[last_.hold_back ? "hold_back" : controller_mode(last_.mode)] += dt;
      if (last_.vsl_valid && std::isfinite(last_.v_vsl_mps)) {
        const double d = last_.v_ego_mps - last_.v_vsl_mps;
        paper_s_[d < -paper_tol_mps_ ? "cbf" : d > paper_tol_mps_ ? "middleway" : "vsl"] += dt;
      }
    }
    if (last_.v_pr_valid && counted && last_.v_pr_mps - last_.v_ego_mps > mph_to_mps(10.0)) below_10mph_s_ += dt;
  }
  have_ctrl_ = true;
  last_ = s;
  if (s.v_pr_valid) deficits_.push_back(s.v_pr_mps - s.v_ego_mps);
}

nlohmann::json DriveSummary::to_json() const {
  using nlohmann::json;
  auto shares = [](const std::map<std::string, double>& s, std::initializer_list<const char*> keys) {
    double total = 0;
    for (const auto& kv : s) total += kv.second;
    json out = json::object();
    for (const char* k : keys) {
      auto it = s.find(k);
      out[k] = total > 0 && it != s.end() ? it->second / total : 0.0;
    }
    return std::make_pair(out, total);
  };
  auto num = [](double v, bool have) { return have && std::isfinite(v) ? json(v) : json(nullptr); };
  double mean = 0;
  for (double d : deficits_) mean += d;
  if (!deficits_.empty()) mean /= double(deficits_.size());
  json j;
  j["mode_share"] = shares(mode_s_, {"cbf", "vsl", "middleway", "normal", "hold_back"}).first;
  const auto paper = shares(paper_s_, {"cbf", "vsl", "middleway"});
  j["mode_share_paper_rule"] = paper.first;
  j["paper_rule_s"] = paper.second;
  j["paper_rule_tolerance_mps"] = paper_tol_mps_;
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
