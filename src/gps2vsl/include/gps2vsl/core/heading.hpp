// Direction of travel from the GPS track: the workspace's one heading estimator (vsl_viz uses
// it too).
//
// Convention, for every angle in this header: a compass bearing, CLOCKWISE FROM NORTH, in
// RADIANS, in [0, 2 pi): north 0, east pi/2, south pi, west 3 pi/2 (as GeographicLib's azimuth
// and as NMEA course over ground, but in radians). Not the math convention (counter-clockwise
// from east): convert with  math_rad = pi/2 - heading_rad.
#pragma once

#include "gps2vsl/core/corridor.hpp"

namespace gps2vsl {

struct HeadingConfig {
  double min_distance_m = 15.0;  // a bearing over less than this is GPS noise
};

// Bearing between the anchor fix and the first later fix at least min_distance_m away; the
// heading is held while the car is stopped or fixes are too close. GeographicLib returns the
// azimuth in degrees; it is converted once, here, to radians (the deployed code fed degrees
// to trigonometric functions).
class HeadingEstimator {
 public:
  explicit HeadingEstimator(HeadingConfig cfg = {}) : cfg_(cfg) {}
  // Returns true when the heading was updated by this fix.
  bool update(const LatLon& p);
  bool valid() const { return valid_; }
  double heading_rad() const { return heading_rad_; }  // clockwise from north, [0, 2 pi)
  void reset() { has_anchor_ = valid_ = false; }

 private:
  HeadingConfig cfg_;
  bool has_anchor_ = false, valid_ = false;
  LatLon anchor_{};
  double heading_rad_ = 0.0;
};

// East or west from the heading against the road's bearing at the car (bearing of
// increasing mile marker). Within max_angle_rad of either way; otherwise Unknown (a ramp,
// crossing the road).
Direction classify_direction(double heading_rad, double road_bearing_rad, double max_angle_rad);

// Smallest signed difference a - b of two angles, in (-pi, pi].
double angle_diff_rad(double a_rad, double b_rad);

}  // namespace gps2vsl
