// reference_road_stepper: the "SUMO alone (libsumo, 0.1 s steps)" reference, stepped on
// request, so that the benchmark can run it in turns with the corridor (core/reference_road.py).
//
//   reference_road_stepper SUMO_ARG...      (the arguments libsumo::Simulation::start takes)
//
// Each line on stdin is a simulated time T in seconds: the simulation steps until it reaches
// T, then one line goes to stdout, "TIME CPU_S STEPS VEHICLE_STEPS PEAK_VEHICLES" (cumulative;
// CPU_S is this process's CPU time since it started, SUMO's start included). End of input
// closes the simulation. Vehicles are counted from the departed and arrived numbers, which
// cost nothing beside the step (Vehicle::getIDCount builds the whole id list). Any error: one
// line on stderr, exit 1.
#include <libsumo/libsumo.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

double cpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args{"sumo"};
    for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
    libsumo::Simulation::start(args);
    const double step_s = libsumo::Simulation::getDeltaT();
    long long steps = 0, vehicle_steps = 0, running = 0, peak = 0;
    std::string line;
    while (std::getline(std::cin, line)) {
      std::size_t used = 0;
      double until_s = NAN;
      try {
        until_s = std::stod(line, &used);
      } catch (const std::logic_error&) {  // stod's invalid_argument, out_of_range
      }
      if (!std::isfinite(until_s) || line.find_first_not_of(" \t\r", used) != std::string::npos)
        throw std::runtime_error("not a simulated time: '" + line + "'");
      // steps while the next one ends at or before T (half a step of slack for rounding)
      while (libsumo::Simulation::getTime() + 0.5 * step_s < until_s) {
        libsumo::Simulation::step();
        running += libsumo::Simulation::getDepartedNumber() - libsumo::Simulation::getArrivedNumber();
        vehicle_steps += running;
        if (running > peak) peak = running;
        ++steps;
      }
      std::printf("%.3f %.6f %lld %lld %lld\n", libsumo::Simulation::getTime(), cpuNow(), steps, vehicle_steps,
                  peak);
      std::fflush(stdout);
    }
    libsumo::Simulation::close();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reference_road_stepper: %s\n", e.what());
    return 1;
  }
}
