#include "middleway_sim/core/rds_speed_field.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

#include "middleway_sim/core/units.h"

namespace middleway_sim {
namespace {

// Index i with xs[i] <= x <= xs[i+1], clamped at the ends; *frac in [0,1].
size_t bracket(const std::vector<double>& xs, double x, double* frac) {
  if (xs.size() < 2 || x <= xs.front()) { *frac = 0.0; return 0; }
  if (x >= xs.back()) { *frac = 1.0; return xs.size() - 2; }
  size_t i = std::upper_bound(xs.begin(), xs.end(), x) - xs.begin() - 1;
  *frac = (x - xs[i]) / (xs[i + 1] - xs[i]);
  return i;
}

bool valid_mph(double v) { return std::isfinite(v) && v > 0.0 && v <= 100.0; }

}  // namespace

RdsSpeedField RdsSpeedField::load(const std::string& path) {
  return from_table(CsvTable::read(path));
}

RdsSpeedField RdsSpeedField::parse(const std::string& csv_text, const std::string& name) {
  return from_table(CsvTable::parse(csv_text, name));
}

RdsSpeedField RdsSpeedField::from_table(const CsvTable& t) {
  const size_t c_mm = t.column("milemarker"), c_time = t.column("time_unix_fix");
  size_t c_lane[kLanes];
  for (int l = 0; l < kLanes; ++l) c_lane[l] = t.column("lane" + std::to_string(l + 1) + "_speed");

  // Collect rows keyed by (station mm, unix time).
  std::map<double, std::map<double, std::array<double, kLanes>>> rows;
  std::map<double, bool> times;
  for (size_t r = 0; r < t.rows(); ++r) {
    const double mm = t.number(r, c_mm), unix_s = t.number(r, c_time);
    std::array<double, kLanes> mph{};
    for (int l = 0; l < kLanes; ++l) mph[l] = t.number(r, c_lane[l], /*allow_empty=*/true);
    auto& station = rows[mm];
    if (!station.emplace(unix_s, mph).second) {
      throw std::runtime_error(t.name() + ":" + std::to_string(t.line_of(r)) +
                               ": duplicate sample for station " + std::to_string(mm) +
                               " at time " + std::to_string(unix_s));
    }
    times[unix_s] = true;
  }
  if (times.size() < 2) throw std::runtime_error(t.name() + ": fewer than 2 time samples");
  // The layout is a station x time grid; memory stays bounded by the file's size, not by how
  // its stations and times combine.
  if (double(rows.size()) * double(times.size()) > 4.0 * double(t.rows()) + 4096.0) {
    throw std::runtime_error(t.name() + ": " + std::to_string(rows.size()) + " stations x " +
                             std::to_string(times.size()) + " times for " + std::to_string(t.rows()) +
                             " rows: not a station x time grid");
  }

  RdsSpeedField f;
  f.start_unix_s_ = times.begin()->first;
  std::vector<double> unix_times;
  for (const auto& kv : times) unix_times.push_back(kv.first);
  for (double u : unix_times) f.times_s_.push_back(u - f.start_unix_s_);
  const size_t nt = unix_times.size();

  for (const auto& [mm, samples] : rows) {
    // Rules 1-2: per time, lane speeds with missing lanes from the station's other lanes.
    std::vector<std::array<double, kLanes>> grid(nt);
    std::vector<bool> have(nt, false);
    size_t missing = 0;
    for (size_t k = 0; k < nt; ++k) {
      auto it = samples.find(unix_times[k]);
      double sum = 0.0;
      int n = 0;
      if (it != samples.end()) {
        for (double v : it->second) if (valid_mph(v)) { sum += v; ++n; }
      }
      if (n == 0) { missing += kLanes; continue; }
      have[k] = true;
      for (int l = 0; l < kLanes; ++l) {
        const double v = it->second[l];
        if (valid_mph(v)) {
          grid[k][l] = v;
        } else {
          grid[k][l] = sum / n;
          ++missing;
        }
      }
    }
    // Rule 4.
    std::vector<size_t> valid_k;
    for (size_t k = 0; k < nt; ++k) if (have[k]) valid_k.push_back(k);
    if (valid_k.empty()) { ++f.stations_dropped_; continue; }
    // Rule 3: interpolate in time between the station's valid samples.
    for (size_t k = 0; k < nt; ++k) {
      if (have[k]) continue;
      auto hi = std::lower_bound(valid_k.begin(), valid_k.end(), k);
      if (hi == valid_k.begin()) { grid[k] = grid[*hi]; continue; }
      if (hi == valid_k.end()) { grid[k] = grid[valid_k.back()]; continue; }
      const size_t a = *(hi - 1), b = *hi;
      const double w = double(k - a) / double(b - a);
      for (int l = 0; l < kLanes; ++l) grid[k][l] = (1 - w) * grid[a][l] + w * grid[b][l];
    }
    f.mm_.push_back(mm);
    f.cells_missing_ += missing;
    for (size_t k = 0; k < nt; ++k)
      for (int l = 0; l < kLanes; ++l) f.mps_.push_back(float(mph_to_mps(grid[k][l])));
  }
  if (f.mm_.size() < 2) {
    throw std::runtime_error(t.name() + ": fewer than 2 stations with valid speeds");
  }
  return f;
}

double RdsSpeedField::cell_mps(size_t station, size_t time, int lane) const {
  if (station >= mm_.size() || time >= times_s_.size() || lane < 1 || lane > kLanes) {
    throw std::out_of_range("RdsSpeedField::cell_mps");
  }
  return mps_[(station * times_s_.size() + time) * kLanes + (lane - 1)];
}

double RdsSpeedField::speed_mps(double mm, double t_s, int lane) const {
  if (lane < 1 || lane > kLanes) throw std::out_of_range("lane must be 1..4");
  double fx = 0, ft = 0;
  const size_t i = bracket(mm_, mm, &fx), k = bracket(times_s_, t_s, &ft);
  auto at = [&](size_t s, size_t tt) { return double(cell_mps(s, tt, lane)); };
  return (1 - fx) * ((1 - ft) * at(i, k) + ft * at(i, k + 1)) +
         fx * ((1 - ft) * at(i + 1, k) + ft * at(i + 1, k + 1));
}

double RdsSpeedField::mean_speed_mps(double mm, double t_s) const {
  double s = 0.0;
  for (int l = 1; l <= kLanes; ++l) s += speed_mps(mm, t_s, l);
  return s / kLanes;
}

}  // namespace middleway_sim
