// The I-24 centreline as mile marker -> latitude/longitude (the gps2vsl table, every
// 0.01 mile). Mile markers grow eastward, so a westbound car's mile marker decreases.
#pragma once

#include <string>
#include <vector>

namespace middleway_sim {

struct GeoPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
};

class MileMarkerLine {
 public:
  // Reads `mm,latitude,longitude` (header names as in mm_locations.csv). Throws
  // std::runtime_error on a missing file/column, fewer than 2 points or duplicate markers.
  static MileMarkerLine load(const std::string& path);
  explicit MileMarkerLine(std::vector<double> mm, std::vector<GeoPoint> points);

  double min_mm() const { return mm_.front(); }
  double max_mm() const { return mm_.back(); }
  bool contains(double mm) const { return mm >= min_mm() && mm <= max_mm(); }
  // Linear interpolation between the table's points; throws std::out_of_range outside it.
  GeoPoint position(double mm) const;
  // Course over ground (degrees clockwise from north) of a westbound car at mm.
  double westbound_course_deg(double mm) const;

 private:
  std::vector<double> mm_;
  std::vector<GeoPoint> points_;
};

}  // namespace middleway_sim
