// The local map frame: an East-North-Up tangent plane anchored on the I-24 SMART corridor.
// ROS-free (GeographicLib + Eigen); the ROS layer owns the frame name and the parameters.
#pragma once

#include <Eigen/Core>
#include <GeographicLib/LocalCartesian.hpp>

namespace vsl_viz {

// Default origin: I-24 mile marker 62.00 (gps2vsl's mm_locations.csv), near the middle of the
// corridor's gantries (MM 53.2-70.3), so every gantry lies within ~15 km of it. Height 0 m:
// the map is drawn flat, GPS altitude is ignored.
constexpr double kCorridorOriginLatitudeDeg = 36.0205850;
constexpr double kCorridorOriginLongitudeDeg = -86.6274000;

class LocalMapFrame {
 public:
  explicit LocalMapFrame(double origin_latitude_deg = kCorridorOriginLatitudeDeg,
                         double origin_longitude_deg = kCorridorOriginLongitudeDeg);

  // East, north (and 0 up) in metres from the origin. Altitude is not used: the map is a plane.
  Eigen::Vector3d toMap(double latitude_deg, double longitude_deg) const;
  // Inverse of toMap on the plane z = 0: {latitude_deg, longitude_deg}.
  Eigen::Vector2d toGeodetic(const Eigen::Vector3d& map_m) const;

  double originLatitudeDeg() const { return origin_latitude_deg_; }
  double originLongitudeDeg() const { return origin_longitude_deg_; }

 private:
  double origin_latitude_deg_;
  double origin_longitude_deg_;
  GeographicLib::LocalCartesian enu_;
};

}  // namespace vsl_viz
