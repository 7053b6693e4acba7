#include "gps2vsl/core/heading.hpp"

#include <GeographicLib/Geodesic.hpp>

#include <cmath>

namespace gps2vsl {

bool HeadingEstimator::update(const LatLon& p) {
  if (!has_anchor_) {
    anchor_ = p;
    has_anchor_ = true;
    return false;
  }
  double d_m, azi1_deg, azi2_deg;
  GeographicLib::Geodesic::WGS84().Inverse(anchor_.lat_deg, anchor_.lon_deg, p.lat_deg, p.lon_deg, d_m,
                                           azi1_deg, azi2_deg);
  if (d_m < cfg_.min_distance_m) return false;  // stopped or creeping: hold
  // The forward azimuth at the newer point is the direction the car is going now.
  double h = azi2_deg * kPi / 180.0;
  if (h < 0) h += 2 * kPi;
  heading_rad_ = h;
  valid_ = true;
  anchor_ = p;
  return true;
}

double angle_diff_rad(double a_rad, double b_rad) {
  double d = std::fmod(a_rad - b_rad, 2 * kPi);
  if (d <= -kPi) d += 2 * kPi;
  if (d > kPi) d -= 2 * kPi;
  return d;
}

Direction classify_direction(double heading_rad, double road_bearing_rad, double max_angle_rad) {
  const double c = std::cos(angle_diff_rad(heading_rad, road_bearing_rad));
  const double lim = std::cos(max_angle_rad);
  if (c >= lim) return Direction::East;
  if (c <= -lim) return Direction::West;
  return Direction::Unknown;
}

}  // namespace gps2vsl
