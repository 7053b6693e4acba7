#include "middleway_sim/vsl_schedule.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <stdexcept>

#include "middleway_sim/csv.h"
#include "middleway_sim/units.h"

namespace middleway_sim {

std::vector<Gantry> load_westbound_gantries(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  // gps2vsl's gantries.csv (vsl_id,direction,mile_marker,...) or the original
  // vsl_locations.csv (direction in its `latitude` column).
  const bool project = t.has_column("direction");
  const size_t cid = t.column("vsl_id"),
               cmm = t.column(project ? "mile_marker" : "calculated_milemarker"),
               cdir = t.column(project ? "direction" : "latitude");
  std::vector<Gantry> out;
  for (size_t r = 0; r < t.rows(); ++r) {
    const std::string& dir = t.cell(r, cdir);
    if (dir != "w" && dir != "W") continue;
    out.push_back({int(t.number(r, cid)), t.number(r, cmm)});
  }
  if (out.empty()) throw std::runtime_error(path + ": no westbound gantry (direction 'w')");
  return out;
}

std::vector<VslChange> derive_vsl_schedule(const RdsSpeedField& field,
                                          const std::vector<Gantry>& gantries_in,
                                          const VslRule& rule, double t0_s, double duration_s) {
  if (!(rule.period_s > 0) || !(rule.step_mph > 0) || rule.min_mph > rule.max_mph) {
    throw std::invalid_argument("VslRule: period > 0, step > 0, min <= max");
  }
  // Downstream first (westbound: ascending mile marker is upstream-most last).
  std::vector<Gantry> g = gantries_in;
  std::sort(g.begin(), g.end(), [](const Gantry& a, const Gantry& b) { return a.mm < b.mm; });
  const double sample = field.sample_period_s() > 0 ? field.sample_period_s() : 30.0;

  std::map<int, int> posted;          // gantry -> current mph
  std::map<int, double> changed_at;   // gantry -> time of last change
  std::vector<VslChange> out;
  for (double t = t0_s; t <= t0_s + duration_s + 1e-9; t += rule.period_s) {
    std::vector<int> target(g.size());
    for (size_t i = 0; i < g.size(); ++i) {
      // Rule 1: the mean over the averaging window, at the field's own sampling.
      const double mm = g[i].mm - rule.downstream_mi;
      double sum = 0;
      int n = 0;
      for (double tau = t; tau > t - rule.average_s - 1e-9; tau -= sample) {
        sum += field.mean_speed_mps(mm, std::max(0.0, tau));
        ++n;
      }
      const double mph = mps_to_mph(sum / n);
      // Rule 2.
      double r = std::round(mph / rule.step_mph) * rule.step_mph;
      target[i] = int(std::clamp(r, rule.min_mph, rule.max_mph));
    }
    // Rule 3: from downstream (lowest mm) to upstream.
    for (size_t i = 1; i < g.size(); ++i) {
      target[i] = std::min(target[i], target[i - 1] + int(rule.max_upstream_step_mph));
    }
    // Rule 4 and output.
    for (size_t i = 0; i < g.size(); ++i) {
      const int id = g[i].id;
      auto it = posted.find(id);
      if (it == posted.end()) {
        posted[id] = target[i];
        changed_at[id] = t;
        out.push_back({t, id, target[i]});
      } else if (it->second != target[i] && t - changed_at[id] >= rule.min_hold_s - 1e-9) {
        it->second = target[i];
        changed_at[id] = t;
        out.push_back({t, id, target[i]});
      }
    }
  }
  return out;
}

double posted_mph_at(const std::vector<VslChange>& schedule, int gantry_id, double t_s) {
  double mph = std::nan("");
  for (const auto& c : schedule) {
    if (c.gantry_id == gantry_id && c.t_s <= t_s + 1e-9) mph = c.mph;
  }
  return mph;
}

std::vector<VslChange> load_vsl_schedule_csv(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  const size_t ct = t.column("time_s"), cg = t.column("gantry_id"), cm = t.column("mph");
  std::vector<VslChange> out;
  for (size_t r = 0; r < t.rows(); ++r) {
    const double mph = t.number(r, cm);
    if (mph < 0 || mph > 100 || mph != std::floor(mph)) {
      throw std::runtime_error(path + ":" + std::to_string(t.line_of(r)) + ": mph must be a whole number 0-100");
    }
    out.push_back({t.number(r, ct), int(t.number(r, cg)), int(mph)});
  }
  if (out.empty()) throw std::runtime_error(path + ": no rows");
  return out;
}

void write_vsl_schedule_csv(const std::string& path, const std::vector<VslChange>& schedule,
                            double clock_offset_s, const std::string& label) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  if (!label.empty()) out << "# " << label << "\n";
  out << "time_s,gantry_id,mph\n" << std::fixed << std::setprecision(1);
  for (const auto& c : schedule) out << clock_offset_s + c.t_s << "," << c.gantry_id << "," << c.mph << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace middleway_sim
