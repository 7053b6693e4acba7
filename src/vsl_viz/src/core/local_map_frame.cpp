#include "vsl_viz/core/local_map_frame.h"

namespace vsl_viz {

LocalMapFrame::LocalMapFrame(double origin_latitude_deg, double origin_longitude_deg)
    : origin_latitude_deg_(origin_latitude_deg),
      origin_longitude_deg_(origin_longitude_deg),
      enu_(origin_latitude_deg, origin_longitude_deg, 0.0) {}

Eigen::Vector3d LocalMapFrame::toMap(double latitude_deg, double longitude_deg) const {
  double east_m = 0.0, north_m = 0.0, up_m = 0.0;
  enu_.Forward(latitude_deg, longitude_deg, 0.0, east_m, north_m, up_m);
  // The tangent plane falls below the ellipsoid with distance (~18 m at 15 km): a flat map
  // keeps the car, the road and the gantries at the same height.
  return {east_m, north_m, 0.0};
}

Eigen::Vector2d LocalMapFrame::toGeodetic(const Eigen::Vector3d& map_m) const {
  double latitude_deg = 0.0, longitude_deg = 0.0, height_m = 0.0;
  enu_.Reverse(map_m.x(), map_m.y(), map_m.z(), latitude_deg, longitude_deg, height_m);
  return {latitude_deg, longitude_deg};
}

}  // namespace vsl_viz
