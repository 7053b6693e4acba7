// The I-24 VSL gantries with their true positions and the mile-marker line of the corridor, in
// the local map frame (read from gps2vsl's data/gantries.csv and data/mm_locations.csv, parsed
// by gps2vsl_core's GantryMap and MileMarkerLine).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "gps2vsl/core/corridor.hpp"  // gps2vsl::Direction, as gps2vsl/VslState
#include "vsl_viz/core/local_map_frame.h"

namespace vsl_viz {

struct Gantry {
  int vsl_id = -1;
  gps2vsl::Direction direction = gps2vsl::Direction::Unknown;  // the carriageway the gantry faces
  double mile_marker = 0.0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  Eigen::Vector3d map_m = Eigen::Vector3d::Zero();  // position in the local map frame
};

class GantryTable {
 public:
  // Parses `vsl_id,direction,mile_marker,latitude,longitude` (header line first,
  // direction "e"/"w") with gps2vsl::GantryMap. Throws std::runtime_error naming the line on
  // malformed input, and on a table without rows.
  static GantryTable fromCsv(const std::string& csv_text, const LocalMapFrame& frame);
  static GantryTable load(const std::string& path, const LocalMapFrame& frame);

  const std::vector<Gantry>& gantries() const { return gantries_; }
  const Gantry* find(int vsl_id) const;

  // Gantries within radius_m of the car (straight-line distance in the map plane), of the given
  // direction (all when kUnknown), nearest first.
  std::vector<const Gantry*> near(const Eigen::Vector3d& car_map_m, double radius_m,
                                  gps2vsl::Direction direction) const;

 private:
  std::vector<Gantry> gantries_;
};

// The corridor's mile-marker line (0.01 mile points), drawn as the road under the car.
class MileMarkerLine {
 public:
  // Parses `mm,latitude,longitude` (header line first) with gps2vsl::MileMarkerLine. Throws
  // on bad input.
  static MileMarkerLine fromCsv(const std::string& csv_text, const LocalMapFrame& frame);
  static MileMarkerLine load(const std::string& path, const LocalMapFrame& frame);

  const std::vector<Eigen::Vector3d>& points() const { return points_m_; }
  const std::vector<double>& mileMarkers() const { return mile_markers_; }

  // The contiguous run of line points around the point nearest the car that lie within
  // radius_m of it (empty when the car is farther than radius_m from the line).
  std::vector<Eigen::Vector3d> pointsNear(const Eigen::Vector3d& car_map_m, double radius_m) const;

 private:
  std::vector<double> mile_markers_;
  std::vector<Eigen::Vector3d> points_m_;
};

std::string readTextFile(const std::string& path);  // throws std::runtime_error

}  // namespace vsl_viz
