#include "gps2vsl/core/corridor.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace gps2vsl {

const char* to_string(Direction d) {
  switch (d) {
    case Direction::East: return "east";
    case Direction::West: return "west";
    default: return "unknown";
  }
}

namespace {

std::string trim_blanks(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// Fields of a CSV line without quotes, CR and surrounding blanks.
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim_blanks(cur));
      cur.clear();
    } else if (c != '"' && c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(trim_blanks(cur));
  return out;
}

bool blank_line(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

double to_double(const std::string& s, const std::string& what, int line) {
  std::size_t used = 0;
  double v = std::numeric_limits<double>::quiet_NaN();
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v))
    throw std::runtime_error("line " + std::to_string(line) + ": " + what + " '" + s + "' is not a number");
  return v;
}

LatLon to_lat_lon(const std::string& lat, const std::string& lon, int line) {
  const LatLon p{to_double(lat, "latitude", line), to_double(lon, "longitude", line)};
  if (std::abs(p.lat_deg) > 90.0 || std::abs(p.lon_deg) > 180.0)
    throw std::runtime_error("line " + std::to_string(line) + ": latitude/longitude out of range");
  return p;
}

std::ifstream open_or_throw(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return in;
}

}  // namespace

MileMarkerLine::MileMarkerLine(std::vector<double> mm, std::vector<LatLon> pts)
    : mm_(std::move(mm)), pts_(std::move(pts)) {
  const auto mid = pts_[pts_.size() / 2];
  plane_.Reset(mid.lat_deg, mid.lon_deg, 0.0);
  x_m_.resize(pts_.size());
  y_m_.resize(pts_.size());
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    double z;
    plane_.Forward(pts_[i].lat_deg, pts_[i].lon_deg, 0.0, x_m_[i], y_m_[i], z);
  }
}

MileMarkerLine MileMarkerLine::from_csv(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("mile-marker CSV is empty");
  std::vector<std::pair<double, LatLon>> rows;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (blank_line(line)) continue;
    const auto f = split_csv(line);
    if (f.size() < 3) throw std::runtime_error("line " + std::to_string(n) + ": expected mm,latitude,longitude");
    rows.push_back({to_double(f[0], "mm", n), to_lat_lon(f[1], f[2], n)});
  }
  if (rows.size() < 2) throw std::runtime_error("mile-marker CSV needs at least two rows");
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> mm;
  std::vector<LatLon> pts;
  for (const auto& r : rows) {
    if (!mm.empty() && r.first <= mm.back()) throw std::runtime_error("duplicate mile marker in CSV");
    mm.push_back(r.first);
    pts.push_back(r.second);
  }
  return MileMarkerLine(std::move(mm), std::move(pts));
}

MileMarkerLine MileMarkerLine::from_csv_file(const std::string& path) {
  auto in = open_or_throw(path);
  try {
    return from_csv(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

MileMarkerLine::Projection MileMarkerLine::project(const LatLon& p) const {
  double x, y, z;
  plane_.Forward(p.lat_deg, p.lon_deg, 0.0, x, y, z);
  // Brute force over ~2800 segments (see bench/bench_core.cpp for its cost): no index to get wrong.
  double best_d2 = std::numeric_limits<double>::infinity();
  std::size_t best_i = 0;
  double best_w = 0.0;
  for (std::size_t i = 0; i + 1 < x_m_.size(); ++i) {
    const double dx = x_m_[i + 1] - x_m_[i], dy = y_m_[i + 1] - y_m_[i];
    const double len2 = dx * dx + dy * dy;
    double w = len2 > 0 ? ((x - x_m_[i]) * dx + (y - y_m_[i]) * dy) / len2 : 0.0;
    w = std::clamp(w, 0.0, 1.0);
    const double ex = x_m_[i] + w * dx - x, ey = y_m_[i] + w * dy - y;
    const double d2 = ex * ex + ey * ey;
    if (d2 < best_d2) {
      best_d2 = d2;
      best_i = i;
      best_w = w;
    }
  }
  const double dx = x_m_[best_i + 1] - x_m_[best_i], dy = y_m_[best_i + 1] - y_m_[best_i];
  double bearing = std::atan2(dx, dy);  // clockwise from north: atan2(east, north)
  if (bearing < 0) bearing += 2 * kPi;
  return {mm_[best_i] + best_w * (mm_[best_i + 1] - mm_[best_i]), std::sqrt(best_d2), bearing};
}

LatLon MileMarkerLine::position(double mile_marker) const {
  if (mile_marker <= mm_.front()) return pts_.front();
  if (mile_marker >= mm_.back()) return pts_.back();
  const auto it = std::upper_bound(mm_.begin(), mm_.end(), mile_marker);
  const std::size_t i = static_cast<std::size_t>(it - mm_.begin()) - 1;
  const double w = (mile_marker - mm_[i]) / (mm_[i + 1] - mm_[i]);
  return {pts_[i].lat_deg + w * (pts_[i + 1].lat_deg - pts_[i].lat_deg),
          pts_[i].lon_deg + w * (pts_[i + 1].lon_deg - pts_[i].lon_deg)};
}

double MileMarkerLine::course_deg(double mile_marker, Direction d) const {
  // The 0.01 mile of line around mile_marker (the table's spacing), kept inside the line.
  constexpr double kSpanMm = 0.01;
  double lo = mile_marker - kSpanMm / 2, hi = mile_marker + kSpanMm / 2;
  if (lo < mm_.front()) {
    lo = mm_.front();
    hi = std::min(mm_.back(), lo + kSpanMm);
  } else if (hi > mm_.back()) {
    hi = mm_.back();
    lo = std::max(mm_.front(), hi - kSpanMm);
  }
  const LatLon a = position(d == Direction::West ? hi : lo), b = position(d == Direction::West ? lo : hi);
  double s12_m = 0, azi1_deg = 0, azi2_deg = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, s12_m, azi1_deg, azi2_deg);
  return azi1_deg < 0 ? azi1_deg + 360.0 : azi1_deg;
}

Geofence::Geofence(std::vector<LatLon> polygon) : poly_(std::move(polygon)) {
  if (poly_.size() < 3) throw std::runtime_error("geofence polygon needs at least 3 points");
}

Geofence Geofence::from_json_file(const std::string& path) {
  auto in = open_or_throw(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  const nlohmann::json* pts = nullptr;
  if (j.is_object() && j.contains("polygon_lon_lat")) {
    pts = &j["polygon_lon_lat"];
  } else if (j.is_object() && j.contains("regions") && j["regions"].is_array()) {
    for (const auto& r : j["regions"])
      if (r.is_object() && r.value("type", "") == "polygon" && r.contains("data")) {
        pts = &r["data"];
        break;
      }
  }
  if (pts == nullptr || !pts->is_array()) throw std::runtime_error(path + ": no polygon found");
  std::vector<LatLon> poly;
  for (const auto& p : *pts) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw std::runtime_error(path + ": polygon points must be [lon, lat]");
    poly.push_back({p[1].get<double>(), p[0].get<double>()});
  }
  return Geofence(std::move(poly));
}

bool Geofence::contains(const LatLon& p) const {
  if (!std::isfinite(p.lat_deg) || !std::isfinite(p.lon_deg)) return false;
  bool inside = false;
  for (std::size_t i = 0, j = poly_.size() - 1; i < poly_.size(); j = i++) {
    const auto& a = poly_[i];
    const auto& b = poly_[j];
    if ((a.lat_deg > p.lat_deg) != (b.lat_deg > p.lat_deg)) {
      const double lon_at = a.lon_deg + (p.lat_deg - a.lat_deg) * (b.lon_deg - a.lon_deg) / (b.lat_deg - a.lat_deg);
      if (p.lon_deg < lon_at) inside = !inside;
    }
  }
  return inside;
}

GantryMap::GantryMap(std::vector<Gantry> gantries) : gantries_(std::move(gantries)) {
  for (std::size_t i = 0; i < gantries_.size(); ++i)
    for (std::size_t k = i + 1; k < gantries_.size(); ++k)
      if (gantries_[i].id == gantries_[k].id)
        throw std::runtime_error("duplicate gantry id " + std::to_string(gantries_[i].id));
}

GantryMap GantryMap::from_csv(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("gantry CSV is empty");
  std::vector<Gantry> out;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (blank_line(line)) continue;
    const auto f = split_csv(line);
    if (f.size() < 5)
      throw std::runtime_error("line " + std::to_string(n) + ": expected vsl_id,direction,mile_marker,latitude,longitude");
    Direction d;
    if (f[1] == "e" || f[1] == "E") d = Direction::East;
    else if (f[1] == "w" || f[1] == "W") d = Direction::West;
    else throw std::runtime_error("line " + std::to_string(n) + ": direction '" + f[1] + "' is not e or w");
    const double id = to_double(f[0], "vsl_id", n);
    out.push_back({static_cast<int>(id), d, to_double(f[2], "mile_marker", n), to_lat_lon(f[3], f[4], n)});
  }
  return GantryMap(std::move(out));
}

GantryMap GantryMap::from_csv_file(const std::string& path) {
  auto in = open_or_throw(path);
  try {
    return from_csv(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

const Gantry* GantryMap::find(int id) const {
  for (const auto& g : gantries_)
    if (g.id == id) return &g;
  return nullptr;
}

std::vector<const Gantry*> GantryMap::in_travel_order(Direction d) const {
  std::vector<const Gantry*> out;
  for (const auto& g : gantries_)
    if (g.direction == d) out.push_back(&g);
  std::sort(out.begin(), out.end(), [d](const Gantry* a, const Gantry* b) {
    return d == Direction::East ? a->mile_marker < b->mile_marker : a->mile_marker > b->mile_marker;
  });
  return out;
}

}  // namespace gps2vsl
