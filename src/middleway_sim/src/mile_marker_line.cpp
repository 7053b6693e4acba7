#include "middleway_sim/mile_marker_line.h"

#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "middleway_sim/csv.h"

namespace middleway_sim {

MileMarkerLine MileMarkerLine::load(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  const size_t cm = t.column("mm"), clat = t.column("latitude"), clon = t.column("longitude");
  std::vector<double> mm;
  std::vector<GeoPoint> pts;
  for (size_t r = 0; r < t.rows(); ++r) {
    mm.push_back(t.number(r, cm));
    pts.push_back({t.number(r, clat), t.number(r, clon)});
  }
  try {
    return MileMarkerLine(std::move(mm), std::move(pts));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

MileMarkerLine::MileMarkerLine(std::vector<double> mm, std::vector<GeoPoint> points) {
  if (mm.size() != points.size() || mm.size() < 2) {
    throw std::runtime_error("mile-marker line needs at least 2 points");
  }
  std::vector<size_t> order(mm.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return mm[a] < mm[b]; });
  for (size_t i : order) {
    if (!mm_.empty() && mm[i] <= mm_.back()) {
      throw std::runtime_error("duplicate mile marker " + std::to_string(mm[i]));
    }
    if (points[i].latitude_deg < -90 || points[i].latitude_deg > 90 ||
        points[i].longitude_deg < -180 || points[i].longitude_deg > 180) {
      throw std::runtime_error("latitude/longitude out of range at mm " + std::to_string(mm[i]));
    }
    mm_.push_back(mm[i]);
    points_.push_back(points[i]);
  }
}

GeoPoint MileMarkerLine::position(double mm) const {
  if (!contains(mm)) {
    throw std::out_of_range("mile marker " + std::to_string(mm) + " outside the table [" +
                            std::to_string(min_mm()) + ", " + std::to_string(max_mm()) + "]");
  }
  size_t i = std::upper_bound(mm_.begin(), mm_.end(), mm) - mm_.begin();
  if (i >= mm_.size()) i = mm_.size() - 1;
  const size_t j = i - 1;
  const double f = (mm - mm_[j]) / (mm_[i] - mm_[j]);
  return {points_[j].latitude_deg + f * (points_[i].latitude_deg - points_[j].latitude_deg),
          points_[j].longitude_deg + f * (points_[i].longitude_deg - points_[j].longitude_deg)};
}

double MileMarkerLine::westbound_course_deg(double mm) const {
  // Along the segment the car is on, from its higher to its lower mile marker.
  double hi = std::min(max_mm(), std::max(mm, min_mm()) + 0.005);
  double lo = std::max(min_mm(), hi - 0.01);
  if (hi - lo < 1e-6) hi = std::min(max_mm(), lo + 0.01);
  const GeoPoint a = position(hi), b = position(lo);
  double s12 = 0, azi1 = 0, azi2 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latitude_deg, a.longitude_deg, b.latitude_deg,
                                           b.longitude_deg, s12, azi1, azi2);
  return azi1 < 0 ? azi1 + 360.0 : azi1;
}

}  // namespace middleway_sim
