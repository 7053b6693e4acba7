// Small helpers shared by the ROS layer: message -> core conversions and finiteness checks.
#pragma once

#include <cmath>

#include <can_to_ros/RadarTracks.h>
#include <ros/time.h>

#include "middleway_controller/core/prevailing_speed_estimator.h"

namespace middleway_controller {

inline double toSec(const ros::Time& t) { return t.toSec(); }

inline bool allFinite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

inline RadarTrackObservation toObservation(const can_to_ros::RadarTrack& t) {
  RadarTrackObservation o;
  o.index = t.index;
  o.valid_flag = t.valid;
  o.new_track = t.new_track;
  o.long_dist_m = t.long_dist_m;
  o.lat_dist_m = t.lat_dist_m;
  o.rel_speed_mps = t.rel_speed_mps;
  o.score = t.score;
  return o;
}

}  // namespace middleway_controller
