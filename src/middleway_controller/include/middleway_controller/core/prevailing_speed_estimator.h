// Prevailing speed v_pr: the mean absolute speed of radar-observed vehicles that are faster
// than the ego car, over a sliding window of message time. ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <middleway_common/param_check.h>

namespace middleway_controller {

// One radar track as the estimator needs it (can_to_ros/RadarTrack without ROS).
struct RadarTrackObservation {
  std::uint8_t index = 0;       // 0..15
  bool valid_flag = false;      // TRACK_A.VALID
  bool new_track = false;       // TRACK_A.NEW_TRACK
  double long_dist_m = 0.0;
  double lat_dist_m = 0.0;
  double rel_speed_mps = 0.0;   // track speed minus ego speed
  double score = 0.0;           // TRACK_B.SCORE, NaN when not received
};

// Which tracks count, written down in README.md ("Which radar tracks count").
struct TrackValidityConfig {
  double min_long_dist_m = 1.0;     // closer than this is clutter / our own bumper
  double max_long_dist_m = 200.0;   // beyond the radar's trustworthy range
  double max_abs_lat_dist_m = 12.0; // three lanes either side of ours
  // openpilot's toyota radar_interface rule: a track whose VALID bit drops out for a cycle
  // still counts if SCORE > 50, LONG_DIST < 255 and it was valid since its last reset
  // (reset on NEW_TRACK or LONG_DIST >= 255).
  bool openpilot_score_hold = true;
  double score_hold_min = 50.0;
};

struct PrevailingSpeedConfig {
  double window_s = 5.0;
  // Deployment default: at least 100 detections (track-cycles) in the window. At the
  // TSS2 radar's 20 Hz cycle this is 5 track-seconds: one faster vehicle followed for the
  // whole 5 s window, or five for 1 s each.
  std::size_t min_observations = 100;
  // The deployment counted detections only; requiring distinct tracks guards against one
  // vehicle defining "traffic". 1 reproduces the deployment.
  std::size_t min_distinct_tracks = 1;
  TrackValidityConfig validity;
  // ROS layer: a radar cycle without an ego speed sample this close to its stamp is not used.
  double max_ego_age_s = 0.5;

  middleway::ParamCheck validate() const;
};

struct PrevailingSpeedEstimate {
  std::optional<double> v_pr_mps;   // none when too few observations
  std::size_t num_observations = 0; // observations in the window
  std::size_t num_distinct_tracks = 0;
};

// The ego speed at a given stamp, from the recent ego-speed messages: linear interpolation
// between the two samples around the stamp, else the nearest sample if it is within
// max_gap_s, else none. (The radar cycle and the SPEED frame are stamped independently.)
class EgoSpeedHistory {
 public:
  explicit EgoSpeedHistory(std::size_t capacity = 64) : capacity_(capacity) {}
  // Non-finite samples are ignored (returns false); a stamp older than the newest clears.
  bool add(double t_s, double v_mps);
  std::optional<double> at(double t_s, double max_gap_s) const;
  void clear() { samples_.clear(); }

 private:
  std::size_t capacity_;
  std::deque<std::pair<double, double>> samples_;  // (t_s, v_mps), increasing t_s
};

class PrevailingSpeedEstimator {
 public:
  explicit PrevailingSpeedEstimator(PrevailingSpeedConfig config = {});

  void setConfig(const PrevailingSpeedConfig& config);
  const PrevailingSpeedConfig& config() const { return config_; }

  // Whether a track passes the validity rule; updates the per-index openpilot counter, so
  // call once per track per radar cycle (addRadarCycle does).
  bool acceptTrack(const RadarTrackObservation& track);

  // Adds one radar cycle stamped t_s, with the ego speed at that stamp. Returns false (and
  // stores nothing) when t_s or v_ego is not finite; non-finite tracks are skipped and
  // counted in rejectedNonFinite(). A stamp older than the newest one (bag loop, clock
  // jump back) clears the window, as stale data from another time must not mix in.
  bool addRadarCycle(double t_s, double v_ego_mps, const std::vector<RadarTrackObservation>& tracks);

  // v_pr over the window ending at t_now_s (observations older than t_now_s - window_s drop).
  PrevailingSpeedEstimate estimate(double t_now_s);

  void reset();
  std::uint64_t rejectedNonFinite() const { return rejected_nonfinite_; }

 private:
  struct Sample {
    double t_s;
    double v_abs_mps;
    std::uint8_t index;
  };
  void expire(double t_now_s);

  PrevailingSpeedConfig config_;
  std::deque<Sample> window_;
  double sum_mps_ = 0.0;
  std::vector<int> valid_count_ = std::vector<int>(32, 0);  // openpilot's valid_cnt per index
  std::vector<std::size_t> per_track_ = std::vector<std::size_t>(32, 0);
  std::size_t distinct_ = 0;
  std::optional<double> newest_t_s_;
  std::uint64_t rejected_nonfinite_ = 0;
};

}  // namespace middleway_controller
