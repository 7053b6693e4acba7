// Writes the closed-loop point-mass runs of the CBF tests as CSV (for the README's figure):
//   cbf_closed_loop_trace > trace.csv ; scripts/plot_cbf_closed_loop.py trace.csv doc/cbf_closed_loop.png
#include <cstdio>

#include "../../test/point_mass_loop.h"

using namespace middleway_controller;
using namespace middleway_controller::point_mass;

int main() {
  std::printf("case,t_s,gap_m,v_mps,v_lead_mps,u_mps2,h_m\n");
  struct Case { const char* name; double decel; };
  for (const Case& c : {Case{"lead -3 m/s^2 (followable)", -3.0}, Case{"lead -4 m/s^2", -4.0},
                        Case{"lead -6 m/s^2", -6.0}, Case{"lead -8 m/s^2", -8.0}}) {
    const double t_stop = 30.0 / -c.decel;
    simulate(30.0, 30.0, 75.0, 30.0, 20.0, [&](double t) { return brakeTo(t, 2.0, c.decel, 2.0 + t_stop); }, {},
             [&](double t, double s, double v, double vl, double u, double h) {
               std::printf("%s,%.2f,%.4f,%.4f,%.4f,%.4f,%.4f\n", c.name, t, s, v, vl, u, h);
             });
  }
  return 0;
}
