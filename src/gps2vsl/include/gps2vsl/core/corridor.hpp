// The I-24 SMART corridor's geometry: its mile-marker line, its geofence polygon and its
// VSL gantries. ROS-free; geodesy by GeographicLib.
#pragma once

#include <GeographicLib/LocalCartesian.hpp>
#include <middleway_common/units.h>

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace gps2vsl {

// The workspace's one definition of the units (middleway_common/units.h), named here unqualified.
using middleway::units::kMetersPerMile;
using middleway::units::kMpsPerMph;
constexpr double kPi = 3.14159265358979323846;

struct LatLon {
  double lat_deg;
  double lon_deg;
};

// Values match gps2vsl/VslState DIRECTION_*. East is the direction of increasing mile marker.
enum class Direction : std::uint8_t { Unknown = 0, East = 1, West = 2 };
const char* to_string(Direction d);

// The corridor's mile-marker line (mm_locations.csv), projected onto a local tangent plane so
// that a fix can be projected onto it in metres.
class MileMarkerLine {
 public:
  struct Projection {
    double mile_marker;       // interpolated along the nearest segment
    double lateral_m;         // distance from the line
    double road_bearing_rad;  // bearing of increasing mile marker there, clockwise from north
  };

  // CSV `mm,latitude,longitude` with a header row, any order of rows. Throws on bad input
  // (a non-number, latitude/longitude out of range, a duplicate mile marker, < 2 rows).
  static MileMarkerLine from_csv(std::istream& in);
  static MileMarkerLine from_csv_file(const std::string& path);

  Projection project(const LatLon& p) const;
  LatLon position(double mile_marker) const;  // clamped to the line's ends
  // Course over ground (degrees clockwise from north, [0, 360)) of a car driving in direction d
  // (East: towards higher mile markers, West: lower) at mile_marker: the geodesic azimuth
  // along the 0.01 mile of line centred there (shifted inside the line at its ends).
  double course_deg(double mile_marker, Direction d) const;
  bool contains(double mile_marker) const { return mile_marker >= mm_.front() && mile_marker <= mm_.back(); }
  double first_mile_marker() const { return mm_.front(); }
  double last_mile_marker() const { return mm_.back(); }
  std::size_t size() const { return mm_.size(); }
  // The table's rows, sorted by mile marker.
  const std::vector<double>& mile_markers() const { return mm_; }
  const std::vector<LatLon>& points() const { return pts_; }

 private:
  MileMarkerLine(std::vector<double> mm, std::vector<LatLon> pts);
  std::vector<double> mm_;
  std::vector<LatLon> pts_;
  std::vector<double> x_m_, y_m_;  // east, north in the local plane
  GeographicLib::LocalCartesian plane_;
};

// The corridor polygon. Points as (lon, lat); the test is a ray cast in the lon/lat plane,
// exact enough for a polygon a few tens of km across drawn in lon/lat.
class Geofence {
 public:
  explicit Geofence(std::vector<LatLon> polygon);
  // JSON {"polygon_lon_lat": [[lon, lat], ...]} (the package's data/corridor_polygon.json) or
  // the upstream {"regions": [{"type": "polygon", "data": [[lon, lat], ...]}]}.
  static Geofence from_json_file(const std::string& path);
  bool contains(const LatLon& p) const;
  const std::vector<LatLon>& polygon() const { return poly_; }

 private:
  std::vector<LatLon> poly_;
};

struct Gantry {
  int id;
  Direction direction;
  double mile_marker;
  LatLon position;
};

class GantryMap {
 public:
  explicit GantryMap(std::vector<Gantry> gantries);
  // CSV `vsl_id,direction,mile_marker,latitude,longitude` (data/gantries.csv), direction e/w
  // (either case). Throws on bad input, naming the line.
  static GantryMap from_csv(std::istream& in);
  static GantryMap from_csv_file(const std::string& path);
  const std::vector<Gantry>& all() const { return gantries_; }
  const Gantry* find(int id) const;
  // Gantries of one direction in their order of travel (east: increasing mile marker).
  std::vector<const Gantry*> in_travel_order(Direction d) const;

 private:
  std::vector<Gantry> gantries_;
};

}  // namespace gps2vsl
