// Heading of the car from successive GPS positions in the map frame (the GPS driver gives no
// course). A new heading needs the car to have moved min_baseline_m since the last one, so a
// car at standstill keeps its last heading instead of spinning on GPS noise.
#pragma once

#include <optional>

#include <Eigen/Core>

namespace vsl_viz {

class HeadingEstimator {
 public:
  struct Config {
    double min_baseline_m = 3.0;  // ~10 % of the distance covered between 1 Hz fixes at 30 m/s
    double max_gap_s = 5.0;       // older anchor: re-anchor, do not compute across the gap
  };

  HeadingEstimator() : HeadingEstimator(Config{}) {}
  explicit HeadingEstimator(const Config& config) : config_(config) {}

  // Feeds one fix; returns the current heading (yaw from east, counter-clockwise, rad, in
  // (-pi, pi]) once known, the last one while the car has not moved far enough.
  std::optional<double> update(double t_s, const Eigen::Vector2d& map_position_m);

  std::optional<double> yawRad() const { return yaw_rad_; }
  void reset();

 private:
  Config config_;
  std::optional<double> anchor_t_s_;
  Eigen::Vector2d anchor_m_ = Eigen::Vector2d::Zero();
  std::optional<double> yaw_rad_;
};

}  // namespace vsl_viz
