#include "vsl_viz/heading_estimator.h"

#include <cmath>

namespace vsl_viz {

std::optional<double> HeadingEstimator::update(double t_s, const Eigen::Vector2d& map_position_m) {
  // A fix older than the anchor (a bag played again, a clock jump) or after a long gap starts over.
  if (!anchor_t_s_ || t_s < *anchor_t_s_ || t_s - *anchor_t_s_ > config_.max_gap_s) {
    if (anchor_t_s_ && t_s < *anchor_t_s_) yaw_rad_.reset();
    anchor_t_s_ = t_s;
    anchor_m_ = map_position_m;
    return yaw_rad_;
  }
  const Eigen::Vector2d moved_m = map_position_m - anchor_m_;
  if (moved_m.norm() >= config_.min_baseline_m) {
    yaw_rad_ = std::atan2(moved_m.y(), moved_m.x());
    anchor_t_s_ = t_s;
    anchor_m_ = map_position_m;
  }
  return yaw_rad_;
}

void HeadingEstimator::reset() {
  anchor_t_s_.reset();
  yaw_rad_.reset();
}

}  // namespace vsl_viz
