// check_drive_inputs: the simulator node's own parsers run on a drive's inputs before anything
// starts, so `drive` refuses a bad file with exit 2 instead of failing after the whole stack
// has launched. One definition of what the node accepts: the loaders it uses.
//
//   check_drive_inputs [--leader CSV] [--schedule CSV] [--driver TEXT] [--events TEXT]
//
// Prints nothing and exits 0 when every given input loads; else one line on stderr, exit 2.
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

#include "middleway_sim/core/leader_profile.h"
#include "middleway_sim/core/simulation.h"
#include "middleway_sim/core/vsl_schedule.h"

namespace ms = middleway_sim;

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if ((k != "--leader" && k != "--schedule" && k != "--driver" && k != "--events") || i + 1 >= argc) {
      std::fprintf(stderr, "check_drive_inputs: bad argument '%s' (--leader, --schedule, --driver, --events)\n",
                   k.c_str());
      return 2;
    }
    a[k.substr(2)] = argv[++i];
  }
  std::string what;
  try {
    what = "--leader";
    if (a.count("leader")) ms::LeaderProfile::load(a["leader"]);
    what = "--schedule";
    if (a.count("schedule") && ms::load_vsl_schedule_csv(a["schedule"]).empty())
      throw std::runtime_error(a["schedule"] + ": no rows");
    what = "--driver";
    if (a.count("driver")) ms::parse_driver_script(a["driver"]);
    what = "--events";
    if (a.count("events")) ms::parse_events(a["events"]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "check_drive_inputs: %s %s\n", what.c_str(), e.what());
    return 2;
  }
  return 0;
}
