// Shared helpers of the gtests: the package's real corridor data and tracks along it.
#pragma once

#include "gps2vsl/core/corridor.hpp"
#include "gps2vsl/core/gps_input.hpp"

#include <string>
#include <vector>

namespace gps2vsl::test {

inline std::string data_path(const std::string& name) { return std::string(GPS2VSL_DATA_DIR) + "/" + name; }
inline MileMarkerLine real_line() { return MileMarkerLine::from_csv_file(data_path("mm_locations.csv")); }
inline Geofence real_fence() { return Geofence::from_json_file(data_path("corridor_polygon.json")); }
inline GantryMap real_gantries() { return GantryMap::from_csv_file(data_path("gantries.csv")); }

// Fixes along the mile-marker line from mm_from to mm_to at speed_mps, one every dt_s.
inline std::vector<GpsFix> track(const MileMarkerLine& line, double mm_from, double mm_to, double speed_mps,
                                 double dt_s = 1.0, double t0_s = 1000.0) {
  std::vector<GpsFix> out;
  const double step_mm = speed_mps * dt_s / kMetersPerMile * (mm_to > mm_from ? 1 : -1);
  const int n = static_cast<int>((mm_to - mm_from) / step_mm);
  for (int i = 0; i <= n; ++i) out.push_back({t0_s + i * dt_s, line.position(mm_from + i * step_mm), 0});
  return out;
}

}  // namespace gps2vsl::test
