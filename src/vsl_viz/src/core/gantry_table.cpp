#include "vsl_viz/core/gantry_table.h"

#include <gps2vsl/core/corridor.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vsl_viz {

// The tables are parsed by gps2vsl_core (one reader for the corridor data of the whole stack);
// this file places them in the local map frame.

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

GantryTable GantryTable::fromCsv(const std::string& csv_text, const LocalMapFrame& frame) {
  std::istringstream in(csv_text);
  const auto map = gps2vsl::GantryMap::from_csv(in);
  if (map.all().empty()) throw std::runtime_error("gantry table has no rows");
  GantryTable table;
  for (const auto& src : map.all()) {
    Gantry g;
    g.vsl_id = src.id;
    g.direction = src.direction == gps2vsl::Direction::East ? gps2vsl::Direction::East : gps2vsl::Direction::West;
    g.mile_marker = src.mile_marker;
    g.latitude_deg = src.position.lat_deg;
    g.longitude_deg = src.position.lon_deg;
    g.map_m = frame.toMap(g.latitude_deg, g.longitude_deg);
    table.gantries_.push_back(g);
  }
  return table;
}

GantryTable GantryTable::load(const std::string& path, const LocalMapFrame& frame) {
  try {
    return fromCsv(readTextFile(path), frame);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

const Gantry* GantryTable::find(int vsl_id) const {
  for (const auto& g : gantries_) {
    if (g.vsl_id == vsl_id) return &g;
  }
  return nullptr;
}

std::vector<const Gantry*> GantryTable::near(const Eigen::Vector3d& car_map_m, double radius_m,
                                             gps2vsl::Direction direction) const {
  std::vector<std::pair<double, const Gantry*>> found;
  for (const auto& g : gantries_) {
    if (direction != gps2vsl::Direction::Unknown && g.direction != direction) continue;
    const double d_m = (g.map_m - car_map_m).head<2>().norm();
    if (d_m <= radius_m) found.emplace_back(d_m, &g);
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<const Gantry*> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

MileMarkerLine MileMarkerLine::fromCsv(const std::string& csv_text, const LocalMapFrame& frame) {
  std::istringstream in(csv_text);
  const auto table = gps2vsl::MileMarkerLine::from_csv(in);  // sorted by mile marker
  MileMarkerLine line;
  line.mile_markers_ = table.mile_markers();
  for (const auto& p : table.points()) line.points_m_.push_back(frame.toMap(p.lat_deg, p.lon_deg));
  return line;
}

MileMarkerLine MileMarkerLine::load(const std::string& path, const LocalMapFrame& frame) {
  try {
    return fromCsv(readTextFile(path), frame);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::vector<Eigen::Vector3d> MileMarkerLine::pointsNear(const Eigen::Vector3d& car_map_m,
                                                       double radius_m) const {
  size_t nearest = 0;
  double nearest_d_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < points_m_.size(); ++i) {
    const double d_m = (points_m_[i] - car_map_m).head<2>().norm();
    if (d_m < nearest_d_m) {
      nearest_d_m = d_m;
      nearest = i;
    }
  }
  if (nearest_d_m > radius_m) return {};
  auto within = [&](size_t i) { return (points_m_[i] - car_map_m).head<2>().norm() <= radius_m; };
  size_t first = nearest, last = nearest;
  while (first > 0 && within(first - 1)) --first;
  while (last + 1 < points_m_.size() && within(last + 1)) ++last;
  return {points_m_.begin() + static_cast<std::ptrdiff_t>(first),
          points_m_.begin() + static_cast<std::ptrdiff_t>(last) + 1};
}

}  // namespace vsl_viz
