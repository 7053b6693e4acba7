#include "middleway_sim/core/vsl_schedule.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <stdexcept>

#include "middleway_sim/core/csv.h"
#include "middleway_sim/core/units.h"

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
    out.push_back({t.integer(r, cid, 0, 1000000), t.number(r, cmm)});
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
  // A day at most: an infinite or NaN span would never end the loop below.
  if (!std::isfinite(t0_s) || !std::isfinite(duration_s) || duration_s < 0 || duration_s > 2 * 86400.0 ||
      !(rule.average_s >= 0 && rule.average_s <= 3600.0) || !std::isfinite(rule.min_hold_s)) {
    throw std::invalid_argument("derive_vsl_schedule: start " + std::to_string(t0_s) + " s, duration " +
                                std::to_string(duration_s) + " s: need finite numbers, duration in [0, 172800]");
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
  return vsl_schedule_from_table(CsvTable::read(path));
}

std::vector<VslChange> parse_vsl_schedule_csv(const std::string& text, const std::string& name) {
  return vsl_schedule_from_table(CsvTable::parse(text, name));
}

std::vector<VslChange> vsl_schedule_from_table(const CsvTable& t) {
  const size_t ct = t.column("time_s"), cg = t.column("gantry_id"), cm = t.column("mph");
  std::vector<VslChange> out;
  for (size_t r = 0; r < t.rows(); ++r) {
    const int mph = t.integer(r, cm, 0, 100);
    out.push_back({t.number(r, ct), t.integer(r, cg, 0, 1000000), mph});
  }
  if (out.empty()) throw std::runtime_error(t.name() + ": no rows");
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
