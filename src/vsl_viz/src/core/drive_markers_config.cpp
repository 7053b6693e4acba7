#include "vsl_viz/core/drive_markers_config.h"

namespace vsl_viz {

middleway::ParamCheck DriveMarkersConfig::validate() const {
  middleway::ParamCheck check = scene.validate();
  check.range("origin_latitude_deg", origin_latitude_deg, -90.0, 90.0)
      .range("origin_longitude_deg", origin_longitude_deg, -180.0, 180.0)
      .range("radar_x_m", radar_x_m, -10.0, 10.0)
      .range("radar_y_m", radar_y_m, -5.0, 5.0)
      .range("radar_z_m", radar_z_m, -5.0, 5.0)
      .above("rate_hz", rate_hz, 0.0, 100.0);
  return check;
}

}  // namespace vsl_viz
