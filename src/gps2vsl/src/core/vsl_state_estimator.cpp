#include "gps2vsl/core/vsl_state_estimator.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace gps2vsl {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

VslStateEstimator::VslStateEstimator(MileMarkerLine line, Geofence fence, GantryMap gantries, EstimatorConfig cfg)
    : line_(std::move(line)),
      fence_(std::move(fence)),
      gantries_(std::move(gantries)),
      cfg_(cfg),
      gps_(cfg.gps),
      heading_(cfg.heading),
      selector_(gantries_, cfg.selector),
      limits_(cfg.staleness_s),
      vehicle_mm_(kNaN) {}

FixVerdict VslStateEstimator::on_fix(const GpsFix& fix) {
  gantry_changed_ = false;
  const FixVerdict v = gps_.check(fix);
  if (v != FixVerdict::Accepted && v != FixVerdict::Reanchored) return v;
  if (v == FixVerdict::Reanchored) {
    // The car is somewhere else than the track said: direction and gantry start over.
    heading_.reset();
    direction_ = Direction::Unknown;
    gantry_changed_ = selector_.selected() != nullptr;
    selector_.reset();
  }
  has_fix_ = true;
  fix_t_s_ = fix.t_s;
  in_corridor_ = fence_.contains(fix.position);
  if (in_corridor_) {
    const auto proj = line_.project(fix.position);
    vehicle_mm_ = proj.mile_marker;
    if (heading_.update(fix.position)) {
      const Direction d = classify_direction(heading_.heading_rad(), proj.road_bearing_rad, cfg_.direction_max_angle_deg * kPi / 180.0);
      if (d != Direction::Unknown) direction_ = d;  // across the road (a ramp): keep the last
    }
  } else {
    vehicle_mm_ = kNaN;
    // The direction is only meaningful against the corridor's road: forget it, so that a car
    // that turned around outside does not re-enter with the old one.
    direction_ = Direction::Unknown;
    heading_.update(fix.position);
  }
  gantry_changed_ = selector_.update(in_corridor_, direction_, vehicle_mm_) || gantry_changed_;
  return v;
}

VslStateCore VslStateEstimator::state(double now_s) const {
  VslStateCore s;
  s.fix_t_s = fix_t_s_;
  s.in_corridor = in_corridor_;
  s.direction = direction_;
  s.vehicle_mile_marker = in_corridor_ ? vehicle_mm_ : kNaN;
  s.gantry_mile_marker = s.distance_to_gantry_m = s.posted_limit_mph = s.posted_limit_mps = s.age_s = kNaN;
  const Gantry* g = selector_.selected();
  if (g != nullptr) {
    s.gantry_id = g->id;
    s.gantry_mile_marker = g->mile_marker;
    s.distance_to_gantry_m = selector_.distance_ahead_m(*g, direction_, vehicle_mm_);
    const LimitStatus l = limits_.status(g->id, now_s);
    s.age_s = l.age_s;
    if (l.mph > 0) {
      s.posted_limit_mph = l.mph;
      s.posted_limit_mps = l.mph * kMpsPerMph;
    }
    s.valid = l.valid;
    s.invalid_reason = l.reason;
  }
  // Reasons that outrank the feed's, most basic first.
  std::string why;
  if (!has_fix_) {
    why = "no GPS fix yet";
  } else if (now_s - fix_t_s_ > cfg_.gps_timeout_s) {
    std::ostringstream o;
    o.precision(3);
    o << "no GPS fix for " << (now_s - fix_t_s_) << " s";
    why = o.str();
  } else if (!in_corridor_) {
    why = "outside corridor";
  } else if (g == nullptr) {
    why = direction_ == Direction::Unknown ? "direction unknown" : "no gantry in range";
  }
  if (!why.empty()) {
    s.valid = false;
    s.invalid_reason = why;
  }
  if (!s.valid && s.invalid_reason.empty()) s.invalid_reason = "unknown";
  return s;
}

}  // namespace gps2vsl
