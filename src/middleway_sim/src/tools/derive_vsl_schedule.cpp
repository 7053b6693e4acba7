// derive_vsl_schedule: writes the gps2vsl feed server's schedule CSV for a simulated drive.
//
//   derive_vsl_schedule --rds FILE.csv --gantries gantries.csv --out schedule.csv
//                       [--start-offset S] [--duration S] [--hold S]
//     The schedule DERIVED from the RDS field by the rule in vsl_schedule.h (README: "The
//     derived VSL schedule"), times in ROS time of the simulation (the RDS unix time).
//   derive_vsl_schedule --relative FILE.csv --out schedule.csv
//     A hand-written schedule with times relative to the start of a drive without RDS data
//     (leader-only scenarios), shifted to that drive's ROS time.
// Exits 2 with a message on bad arguments or data.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

#include "middleway_sim/core/rds_speed_field.h"
#include "middleway_sim/core/vsl_schedule.h"

namespace ms = middleway_sim;

namespace {

// The whole argument as a finite number in [lo, hi], or std::invalid_argument naming it.
double number_arg(const std::string& name, const std::string& text, double lo, double hi) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v) || v < lo || v > hi) {
    throw std::invalid_argument("--" + name + " '" + text + "': must be a finite number in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k.rfind("--", 0) != 0 || i + 1 >= argc) {
      std::fprintf(stderr, "derive_vsl_schedule: bad argument '%s' (see the comment at the top of the source / README)\n", k.c_str());
      return 2;
    }
    a[k.substr(2)] = argv[++i];
  }
  try {
    if (!a.count("out")) throw std::invalid_argument("--out is required");
    if (a.count("relative")) {
      auto s = ms::load_vsl_schedule_csv(a["relative"]);
      ms::write_vsl_schedule_csv(a["out"], s, ms::kNoFieldEpochS, "");
      std::fprintf(stderr, "derive_vsl_schedule: %zu rows shifted by %.0f s -> %s\n", s.size(), ms::kNoFieldEpochS,
                   a["out"].c_str());
      return 0;
    }
    if (!a.count("rds") || !a.count("gantries")) throw std::invalid_argument("--rds and --gantries are required");
    // Every argument is checked before the (large) RDS file is read.
    ms::VslRule rule;
    if (a.count("hold")) rule.min_hold_s = number_arg("hold", a["hold"], 0.0, 3600.0);
    const double t0 = a.count("start-offset") ? number_arg("start-offset", a["start-offset"], 0.0, 86400.0) : 0.0;
    // A day at most (derive_vsl_schedule steps through it every 30 s).
    const double dur_arg = a.count("duration") ? number_arg("duration", a["duration"], 0.0, 86400.0) : -1.0;
    for (const auto& kv : a)
      if (kv.first != "rds" && kv.first != "gantries" && kv.first != "out" && kv.first != "hold" &&
          kv.first != "start-offset" && kv.first != "duration")
        throw std::invalid_argument("unknown option --" + kv.first);
    const auto field = ms::RdsSpeedField::load(a["rds"]);
    const auto gantries = ms::load_westbound_gantries(a["gantries"]);
    const double dur = dur_arg >= 0 ? dur_arg : field.duration_s() - t0;
    if (t0 < 0 || t0 > field.duration_s()) throw std::invalid_argument("--start-offset outside the RDS file's time span");
    // Start two minutes early so that the first rows hold at the drive's start.
    const auto s = ms::derive_vsl_schedule(field, gantries, rule, std::max(0.0, t0 - 120.0), dur + 120.0);
    ms::write_vsl_schedule_csv(a["out"], s, field.start_unix_s(), "");
    std::fprintf(stderr,
                 "derive_vsl_schedule: %zu rows for %zu westbound gantries, field %s (%zu stations, %zu samples, "
                 "%zu of %zu lane cells filled) -> %s (DERIVED: downstream %.1f mi, %.0f s mean, %g mph steps in "
                 "[%g, %g], upstream step <= %g mph, hold %.0f s)\n",
                 s.size(), gantries.size(), a["rds"].c_str(), field.station_mm().size(), field.samples(),
                 field.cells_missing(), field.cells_total(), a["out"].c_str(), rule.downstream_mi, rule.average_s,
                 rule.step_mph, rule.min_mph, rule.max_mph, rule.max_upstream_step_mph, rule.min_hold_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "derive_vsl_schedule: %s\n", e.what());
    return 2;
  }
  return 0;
}
