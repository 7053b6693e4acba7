// vsl_viz_print_defaults: the core's parameter defaults and the mode palette as JSON, for the
// tests that compare them with the launch file's values and the report's palette.py.
#include <cstdio>
#include <string>

#include "vsl_viz/core/drive_markers_config.h"
#include "vsl_viz/core/palette.h"

namespace {
std::string rgb(const vsl_viz::Rgba& c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.6g, %.6g, %.6g]", c.r, c.g, c.b);
  return buf;
}
}  // namespace

int main() {
  const vsl_viz::DriveMarkersConfig c;
  std::printf("{\n  \"params\": {\n");
  std::printf("    \"gantry_table\": \"%s\",\n    \"mile_marker_line\": \"%s\",\n", c.gantry_table.c_str(),
              c.mile_marker_line.c_str());
  std::printf("    \"origin_latitude_deg\": %.10g,\n    \"origin_longitude_deg\": %.10g,\n", c.origin_latitude_deg,
              c.origin_longitude_deg);
  std::printf("    \"radar_x_m\": %.10g,\n    \"radar_y_m\": %.10g,\n    \"radar_z_m\": %.10g,\n", c.radar_x_m,
              c.radar_y_m, c.radar_z_m);
  std::printf("    \"publish_tf\": %s,\n    \"rate_hz\": %.10g,\n", c.publish_tf ? "true" : "false", c.rate_hz);
  std::printf("    \"map_frame\": \"%s\",\n    \"base_frame\": \"%s\",\n    \"radar_frame\": \"%s\",\n",
              c.scene.map_frame.c_str(), c.scene.base_frame.c_str(), c.scene.radar_frame.c_str());
  std::printf("    \"gantry_radius_m\": %.10g,\n    \"road_radius_m\": %.10g\n  },\n", c.scene.gantry_radius_m,
              c.scene.road_radius_m);
  std::printf("  \"mode_rgb\": {\n");
  for (int m = 0; m <= 4; ++m) {
    std::printf("    \"%d\": %s%s\n", m, rgb(vsl_viz::modeColor(static_cast<std::uint8_t>(m))).c_str(),
                m < 4 ? "," : "");
  }
  std::printf("  },\n  \"fcw_rgb\": %s,\n  \"hold_back_rgb\": %s\n}\n", rgb(vsl_viz::colors::kFcw).c_str(),
              rgb(vsl_viz::colors::kHoldBack).c_str());
  return 0;
}
