#include "middleway_controller/core/prevailing_speed_estimator.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace middleway_controller {

namespace {
// LONG_DIST >= 255 m is the radar's "no target" value (openpilot treats it so).
constexpr double kNoTargetLongDistM = 255.0;
}  // namespace

bool EgoSpeedHistory::add(double t_s, double v_mps) {
  if (!std::isfinite(t_s) || !std::isfinite(v_mps)) return false;
  if (!samples_.empty() && t_s < samples_.back().first) samples_.clear();
  samples_.emplace_back(t_s, v_mps);
  while (samples_.size() > capacity_) samples_.pop_front();
  return true;
}

std::optional<double> EgoSpeedHistory::at(double t_s, double max_gap_s) const {
  if (samples_.empty() || !std::isfinite(t_s)) return std::nullopt;
  // first sample with stamp >= t_s
  auto after = std::lower_bound(samples_.begin(), samples_.end(), t_s,
                                [](const std::pair<double, double>& s, double t) { return s.first < t; });
  if (after != samples_.end() && after != samples_.begin()) {
    const auto before = std::prev(after);
    const double span_s = after->first - before->first;
    if (span_s <= max_gap_s) {
      const double w = span_s > 0.0 ? (t_s - before->first) / span_s : 0.0;
      return before->second + w * (after->second - before->second);
    }
  }
  double best_gap_s = std::numeric_limits<double>::infinity();
  double best_v = 0.0;
  for (auto it : {after, after == samples_.begin() ? samples_.end() : std::prev(after)}) {
    if (it == samples_.end()) continue;
    const double gap_s = std::abs(it->first - t_s);
    if (gap_s < best_gap_s) {
      best_gap_s = gap_s;
      best_v = it->second;
    }
  }
  if (best_gap_s <= max_gap_s) return best_v;
  return std::nullopt;
}

PrevailingSpeedEstimator::PrevailingSpeedEstimator(PrevailingSpeedConfig config) : config_(config) {}

void PrevailingSpeedEstimator::setConfig(const PrevailingSpeedConfig& config) { config_ = config; }

void PrevailingSpeedEstimator::reset() {
  window_.clear();
  sum_mps_ = 0.0;
  std::fill(valid_count_.begin(), valid_count_.end(), 0);
  std::fill(per_track_.begin(), per_track_.end(), 0);
  distinct_ = 0;
  newest_t_s_.reset();
}

bool PrevailingSpeedEstimator::acceptTrack(const RadarTrackObservation& track) {
  const TrackValidityConfig& v = config_.validity;
  if (!std::isfinite(track.long_dist_m) || !std::isfinite(track.lat_dist_m) ||
      !std::isfinite(track.rel_speed_mps)) {
    return false;
  }
  int& count = valid_count_[track.index % valid_count_.size()];
  const bool no_target = track.long_dist_m >= kNoTargetLongDistM;
  if (no_target || track.new_track) count = 0;
  if (track.valid_flag && !no_target) {
    ++count;
  } else if (count > 0) {
    --count;
  }
  bool valid = track.valid_flag;
  if (!valid && v.openpilot_score_hold) {
    valid = std::isfinite(track.score) && track.score > v.score_hold_min && !no_target && count > 0;
  }
  if (!valid || no_target) return false;
  if (track.long_dist_m < v.min_long_dist_m || track.long_dist_m > v.max_long_dist_m) return false;
  if (std::abs(track.lat_dist_m) > v.max_abs_lat_dist_m) return false;
  return true;
}

bool PrevailingSpeedEstimator::addRadarCycle(double t_s, double v_ego_mps,
                                             const std::vector<RadarTrackObservation>& tracks) {
  if (!std::isfinite(t_s) || !std::isfinite(v_ego_mps)) {
    ++rejected_nonfinite_;
    return false;
  }
  if (newest_t_s_ && t_s < *newest_t_s_) reset();
  newest_t_s_ = t_s;
  for (const RadarTrackObservation& track : tracks) {
    if (!std::isfinite(track.long_dist_m) || !std::isfinite(track.lat_dist_m) ||
        !std::isfinite(track.rel_speed_mps)) {
      ++rejected_nonfinite_;
      continue;
    }
    if (!acceptTrack(track)) continue;
    // Faster than the ego car: positive relative speed (as deployed).
    if (track.rel_speed_mps <= 0.0) continue;
    const std::uint8_t index = track.index % per_track_.size();
    window_.push_back({t_s, v_ego_mps + track.rel_speed_mps, index});
    sum_mps_ += window_.back().v_abs_mps;
    if (per_track_[index]++ == 0) ++distinct_;
  }
  return true;
}

void PrevailingSpeedEstimator::expire(double t_now_s) {
  const double oldest_kept_s = t_now_s - config_.window_s;
  while (!window_.empty() && window_.front().t_s <= oldest_kept_s) {
    sum_mps_ -= window_.front().v_abs_mps;
    if (--per_track_[window_.front().index] == 0) --distinct_;
    window_.pop_front();
  }
  if (window_.empty()) sum_mps_ = 0.0;  // no drift from repeated add/subtract
}

PrevailingSpeedEstimate PrevailingSpeedEstimator::estimate(double t_now_s) {
  PrevailingSpeedEstimate out;
  if (!std::isfinite(t_now_s)) return out;
  expire(t_now_s);
  out.num_observations = window_.size();
  out.num_distinct_tracks = distinct_;
  if (!window_.empty() && window_.size() >= config_.min_observations &&
      distinct_ >= config_.min_distinct_tracks) {
    out.v_pr_mps = sum_mps_ / static_cast<double>(window_.size());
  }
  return out;
}

}  // namespace middleway_controller
