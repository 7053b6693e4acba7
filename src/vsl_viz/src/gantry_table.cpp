#include "vsl_viz/gantry_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vsl_viz {
namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    // Trim blanks, a trailing CR and quotes.
    const auto first = field.find_first_not_of(" \t\r\"");
    const auto last = field.find_last_not_of(" \t\r\"");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  return fields;
}

double parseNumber(const std::string& text, const std::string& what, int line_no) {
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw std::runtime_error("line " + std::to_string(line_no) + ": " + what + " is not a number: '" +
                           text + "'");
}

// Calls row(fields, line_no) for each data line (the first line is the header).
template <typename Row>
void forEachRow(const std::string& csv_text, size_t expected_fields, Row row) {
  std::istringstream in(csv_text);
  std::string line;
  int line_no = 0;
  bool header = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (header) {
      header = false;
      continue;
    }
    const auto fields = splitCsvLine(line);
    if (fields.size() != expected_fields) {
      throw std::runtime_error("line " + std::to_string(line_no) + ": expected " +
                               std::to_string(expected_fields) + " fields, got " +
                               std::to_string(fields.size()));
    }
    row(fields, line_no);
  }
}

void checkLatLon(double latitude_deg, double longitude_deg, int line_no) {
  if (std::abs(latitude_deg) > 90.0 || std::abs(longitude_deg) > 180.0) {
    throw std::runtime_error("line " + std::to_string(line_no) + ": latitude/longitude out of range");
  }
}

}  // namespace

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

GantryTable GantryTable::fromCsv(const std::string& csv_text, const LocalMapFrame& frame) {
  GantryTable table;
  forEachRow(csv_text, 5, [&](const std::vector<std::string>& f, int line_no) {
    Gantry g;
    g.vsl_id = static_cast<int>(parseNumber(f[0], "vsl_id", line_no));
    if (f[1] == "e" || f[1] == "E") {
      g.direction = TravelDirection::kEast;
    } else if (f[1] == "w" || f[1] == "W") {
      g.direction = TravelDirection::kWest;
    } else {
      throw std::runtime_error("line " + std::to_string(line_no) + ": direction must be e or w, got '" +
                               f[1] + "'");
    }
    g.mile_marker = parseNumber(f[2], "mile_marker", line_no);
    g.latitude_deg = parseNumber(f[3], "latitude_deg", line_no);
    g.longitude_deg = parseNumber(f[4], "longitude_deg", line_no);
    checkLatLon(g.latitude_deg, g.longitude_deg, line_no);
    if (table.find(g.vsl_id)) {
      throw std::runtime_error("line " + std::to_string(line_no) + ": duplicate vsl_id " + f[0]);
    }
    g.map_m = frame.toMap(g.latitude_deg, g.longitude_deg);
    table.gantries_.push_back(g);
  });
  if (table.gantries_.empty()) throw std::runtime_error("gantry table has no rows");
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
                                             TravelDirection direction) const {
  std::vector<std::pair<double, const Gantry*>> found;
  for (const auto& g : gantries_) {
    if (direction != TravelDirection::kUnknown && g.direction != direction) continue;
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
  std::vector<std::pair<double, Eigen::Vector3d>> rows;
  forEachRow(csv_text, 3, [&](const std::vector<std::string>& f, int line_no) {
    const double mm = parseNumber(f[0], "mile_marker", line_no);
    const double lat = parseNumber(f[1], "latitude_deg", line_no);
    const double lon = parseNumber(f[2], "longitude_deg", line_no);
    checkLatLon(lat, lon, line_no);
    rows.emplace_back(mm, frame.toMap(lat, lon));
  });
  if (rows.size() < 2) throw std::runtime_error("mile-marker line needs at least 2 rows");
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  MileMarkerLine line;
  for (const auto& r : rows) {
    line.mile_markers_.push_back(r.first);
    line.points_m_.push_back(r.second);
  }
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
