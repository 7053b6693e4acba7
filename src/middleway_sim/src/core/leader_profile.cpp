#include "middleway_sim/core/leader_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace middleway_sim {

LeaderProfile LeaderProfile::load(const std::string& path) {
  return from_table(CsvTable::read(path));
}

LeaderProfile LeaderProfile::parse(const std::string& csv_text, const std::string& name) {
  return from_table(CsvTable::parse(csv_text, name));
}

LeaderProfile LeaderProfile::from_table(const CsvTable& t) {
  LeaderProfile p;
  const size_t ct = t.column("time_s"), cv = t.column("speed_mps");
  p.has_lane_ = t.has_column("lane");
  const size_t cl = p.has_lane_ ? t.column("lane") : 0;
  for (size_t r = 0; r < t.rows(); ++r) {
    const std::string where = t.name() + ":" + std::to_string(t.line_of(r)) + ": ";
    const double time = t.number(r, ct), v = t.number(r, cv);
    if (!std::isfinite(time) || (!p.t_.empty() && time <= p.t_.back())) {
      throw std::runtime_error(where + "time_s must increase");
    }
    if (!std::isfinite(v) || v < 0.0 || v > 70.0) {
      throw std::runtime_error(where + "speed_mps must be within [0, 70]");
    }
    int lane = 0;
    if (p.has_lane_) {
      const double l = t.number(r, cl);
      if (l != std::floor(l) || l < 1 || l > 4) throw std::runtime_error(where + "lane must be 1..4");
      lane = int(l);
    }
    p.t_.push_back(time);
    p.v_.push_back(v);
    p.lane_.push_back(lane);
  }
  if (p.t_.size() < 2) throw std::runtime_error(t.name() + ": a leader needs at least 2 rows");
  return p;
}

double LeaderProfile::speed_mps(double t_s) const {
  if (t_s <= t_.front()) return v_.front();
  if (t_s >= t_.back()) return v_.back();
  const size_t i = std::upper_bound(t_.begin(), t_.end(), t_s) - t_.begin();
  const double f = (t_s - t_[i - 1]) / (t_[i] - t_[i - 1]);
  return v_[i - 1] + f * (v_[i] - v_[i - 1]);
}

int LeaderProfile::lane(double t_s) const {
  if (t_s <= t_.front()) return lane_.front();
  const size_t i = std::upper_bound(t_.begin(), t_.end(), t_s) - t_.begin();
  return lane_[i - 1];
}

}  // namespace middleway_sim
