#include "gps2vsl/core/gantry_selector.hpp"

#include <cmath>

namespace gps2vsl {

double GantrySelector::distance_ahead_m(const Gantry& g, Direction direction, double vehicle_mile_marker) const {
  const double sign = direction == Direction::West ? -1.0 : 1.0;
  return sign * (g.mile_marker - vehicle_mile_marker) * kMetersPerMile;
}

bool GantrySelector::update(bool in_corridor, Direction direction, double vehicle_mile_marker) {
  const Gantry* before = selected_;
  if (!in_corridor || !std::isfinite(vehicle_mile_marker)) {
    selected_ = nullptr;
    return before != selected_;
  }
  if (direction == Direction::Unknown) return false;
  if (selected_ != nullptr) {
    const double ahead = distance_ahead_m(*selected_, direction, vehicle_mile_marker);
    if (selected_->direction != direction || ahead > cfg_.range_m || ahead < -cfg_.release_behind_m)
      selected_ = nullptr;
  }
  const Gantry* candidate = nullptr;
  double best = cfg_.range_m;
  for (const auto& g : map_.all()) {
    if (g.direction != direction) continue;
    const double ahead = distance_ahead_m(g, direction, vehicle_mile_marker);
    if (ahead >= 0.0 && ahead <= best) {
      best = ahead;
      candidate = &g;
    }
  }
  if (candidate != nullptr) selected_ = candidate;
  return before != selected_;
}

}  // namespace gps2vsl
