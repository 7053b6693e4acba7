// The whole gps2vsl pipeline without ROS: fixes in, feed outcomes in, the state out.
#pragma once

#include "gps2vsl/core/corridor.hpp"
#include "gps2vsl/core/gantry_selector.hpp"
#include "gps2vsl/core/gps_input.hpp"
#include "gps2vsl/core/heading.hpp"
#include "gps2vsl/core/vsl_feed.hpp"

#include <limits>
#include <string>

namespace gps2vsl {

struct EstimatorConfig {
  GpsValidatorConfig gps;
  HeadingConfig heading;
  GantrySelectorConfig selector;
  double direction_max_angle_deg = 60.0;  // from the road bearing: east or west, else unknown
  double staleness_s = 15.0;
  double gps_timeout_s = 2.0;  // no accepted fix for longer: the state is invalid
};

// What /vsl/state carries.
struct VslStateCore {
  double fix_t_s = 0;  // stamp of the last accepted fix
  bool in_corridor = false;
  Direction direction = Direction::Unknown;
  int gantry_id = -1;
  double gantry_mile_marker = std::numeric_limits<double>::quiet_NaN();
  double vehicle_mile_marker = std::numeric_limits<double>::quiet_NaN();
  double distance_to_gantry_m = std::numeric_limits<double>::quiet_NaN();
  double posted_limit_mph = std::numeric_limits<double>::quiet_NaN();
  double posted_limit_mps = std::numeric_limits<double>::quiet_NaN();
  bool valid = false;
  double age_s = std::numeric_limits<double>::quiet_NaN();
  std::string invalid_reason;
};

class VslStateEstimator {
 public:
  VslStateEstimator(MileMarkerLine line, Geofence fence, GantryMap gantries, EstimatorConfig cfg = {});
  // Returns the verdict; gantry_changed() then says whether a fetch should be requested.
  FixVerdict on_fix(const GpsFix& fix);
  bool gantry_changed() const { return gantry_changed_; }
  void on_fetch(const FetchOutcome& outcome) { limits_.on_fetch(outcome); }
  VslStateCore state(double now_s) const;

  const GpsCounters& gps_counters() const { return gps_.counters(); }
  const FeedCounters& feed_counters() const { return limits_.counters(); }
  const VslLimitTracker& limits() const { return limits_; }
  const GantryMap& gantries() const { return gantries_; }
  const MileMarkerLine& line() const { return line_; }
  const Geofence& fence() const { return fence_; }
  bool heading_valid() const { return heading_.valid(); }
  double heading_rad() const { return heading_.heading_rad(); }

 private:
  MileMarkerLine line_;
  Geofence fence_;
  GantryMap gantries_;
  EstimatorConfig cfg_;
  GpsValidator gps_;
  HeadingEstimator heading_;
  GantrySelector selector_;
  VslLimitTracker limits_;
  bool has_fix_ = false, in_corridor_ = false, gantry_changed_ = false;
  double fix_t_s_ = 0, vehicle_mm_;
  Direction direction_ = Direction::Unknown;
};

}  // namespace gps2vsl
