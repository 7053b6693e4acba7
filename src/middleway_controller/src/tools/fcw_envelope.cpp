// The forward-collision warning's envelope over the grid of issue 12 (lead decelerations -3 to
// -9 m/s^2, speeds 10 to 35 m/s, initial gaps at 1, 2 and 3 s headway + s_min): for each case
// whether it ends in a collision without a driver, when the warning came, and how long before
// the first moment a driver braking at -8 m/s^2 after 1.5 s of reaction could no longer avoid
// it. Prints a table (stdout) and, with --csv FILE, the rows for the plot
// (scripts/plot_fcw_envelope.py). --ttc S and --demand S set the warning's two rules
// (fcw_ttc_threshold_s, fcw_demand_persist_s), to compare variants.
//   middleway_controller_fcw_envelope [--csv FILE] [--ttc S] [--demand S]
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <string>

#include "../../test/point_mass_loop.h"

using namespace middleway_controller;
using namespace middleway_controller::point_mass;

int main(int argc, char** argv) {
  FILE* csv = nullptr;
  SpeedControllerConfig cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "usage: %s [--csv FILE] [--ttc S] [--demand S]\n", argv[0]);
      return 2;
    }
    const char* value = argv[++i];
    if (arg == "--csv") {
      csv = std::fopen(value, "w");
      if (!csv) {
        std::fprintf(stderr, "cannot write %s\n", value);
        return 2;
      }
    } else if (arg == "--ttc" || arg == "--demand") {
      char* end = nullptr;
      const double v = std::strtod(value, &end);
      (arg == "--ttc" ? cfg.fcw.ttc_threshold_s : cfg.fcw.demand_persist_s) = v;
      if (*end != '\0' || !cfg.validate().ok()) {
        std::fprintf(stderr, "%s %s: %s\n", arg.c_str(), value, cfg.validate().message().c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: %s [--csv FILE] [--ttc S] [--demand S]\n", argv[0]);
      return 2;
    }
  }
  if (csv) std::fprintf(csv, "lead_decel_mps2,v0_mps,gap0_m,collision,min_gap_m,t_fcw_s,t_last_s,lead_time_s,avoidable_at_onset,fcw_onsets\n");
  std::printf("%8s %6s %7s | %9s %9s | %7s %7s %9s %s\n", "decel", "v0", "gap0", "collision", "min_gap", "t_fcw",
              "t_last", "lead_time", "note");
  int collisions = 0, warned_in_time = 0, unavoidable = 0, safe = 0, safe_warned = 0;
  double worst_lead_s = 1e9;
  for (const Scenario& sc : envelopeGrid()) {
    const EnvelopeCase e = evaluateCase(sc, cfg);
    std::string note;
    if (e.collision) {
      ++collisions;
      if (!e.avoidable_at_onset) {
        ++unavoidable;
        note = "a driver warned at the lead's braking onset could not avoid it";
      } else if (e.lead_time_s && *e.lead_time_s >= 0.0) {
        ++warned_in_time;
        worst_lead_s = std::min(worst_lead_s, *e.lead_time_s);
      } else {
        note = "WARNING LATE";
      }
    } else {
      ++safe;
      if (e.t_fcw_s) {
        ++safe_warned;
        note = "warning without collision";
      }
    }
    auto opt = [](const std::optional<double>& v) { return v ? *v : -1.0; };
    std::printf("%8.1f %6.1f %7.1f | %9s %9.2f | %7.2f %7.2f %9.2f %s\n", sc.lead_decel, sc.v0, sc.gap0,
                e.collision ? "yes" : "no", e.min_gap_m, opt(e.t_fcw_s), opt(e.t_last_s), opt(e.lead_time_s),
                note.c_str());
    if (csv) {
      std::fprintf(csv, "%.1f,%.1f,%.1f,%d,%.3f,%.2f,%.2f,%.2f,%d,%d\n", sc.lead_decel, sc.v0, sc.gap0, e.collision,
                   e.min_gap_m, opt(e.t_fcw_s), opt(e.t_last_s), opt(e.lead_time_s), e.avoidable_at_onset,
                   e.fcw_onsets);
    }
  }
  std::printf("\n%d cases: %d end in a collision without a driver (%d of them unavoidable for a driver warned at "
              "the onset), warned in time in %d of the other %d, worst lead time %.2f s; %d cases without "
              "collision, %d of them with a warning\n",
              static_cast<int>(envelopeGrid().size()), collisions, unavoidable, warned_in_time, collisions - unavoidable,
              worst_lead_s, safe, safe_warned);
  if (csv) std::fclose(csv);
  return 0;
}
