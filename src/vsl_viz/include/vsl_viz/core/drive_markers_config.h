// Every parameter of the drive view with its default: the one place they are written. The
// ROS layer overrides them from the private namespace (middleway::ParamReader) and refuses to
// start when validate() finds a violation.
#pragma once

#include <string>

#include <middleway_common/param_check.h>

#include "vsl_viz/core/drive_scene.h"
#include "vsl_viz/core/local_map_frame.h"

namespace vsl_viz {

struct DriveMarkersConfig {
  std::string gantry_table;      // empty: gps2vsl's data/gantries.csv
  std::string mile_marker_line;  // empty: gps2vsl's data/mm_locations.csv
  double origin_latitude_deg = kCorridorOriginLatitudeDeg;
  double origin_longitude_deg = kCorridorOriginLongitudeDeg;
  // base_link -> radar: the radar behind the front bumper (RAV4: rear axle to bumper ~3.6 m).
  double radar_x_m = 3.6;
  double radar_y_m = 0.0;
  double radar_z_m = 0.5;
  bool publish_tf = true;  // map -> base_link from the GPS fixes
  double rate_hz = 10.0;   // marker publication
  DriveScene::Config scene;

  middleway::ParamCheck validate() const;
};

}  // namespace vsl_viz
