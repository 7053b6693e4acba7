// Python binding (pybind11): middleway_sim.radar, the radar model's one set of constants
// (RadarParams) for Python. The fleet itself (core/fleet.h) runs inside middleway_sumo's C++
// run (middleway_sumo.sumo_fleet), which reads SUMO through libsumo's C++ API.
#include <pybind11/pybind11.h>

#include "middleway_sim/core/radar_model.h"

namespace py = pybind11;
namespace ms = middleway_sim;

PYBIND11_MODULE(radar, m) {
  m.doc() = "middleway_sim's RAV4 radar model: its constants";

  py::class_<ms::RadarParams>(m, "RadarParams", "the radar model's constants (radar_model.h), read-only")
      .def(py::init<>())
      .def_readonly("max_range_m", &ms::RadarParams::max_range_m)
      .def_readonly("min_range_m", &ms::RadarParams::min_range_m)
      .def_readonly("max_lateral_m", &ms::RadarParams::max_lateral_m)
      .def_readonly("lane_width_m", &ms::RadarParams::lane_width_m)
      .def_readonly("long_noise_m", &ms::RadarParams::long_noise_m)
      .def_readonly("lat_noise_m", &ms::RadarParams::lat_noise_m)
      .def_readonly("speed_noise_mps", &ms::RadarParams::speed_noise_mps)
      .def_readonly("dropout_probability", &ms::RadarParams::dropout_probability)
      .def_readonly("lane_change_duration_s", &ms::RadarParams::lane_change_duration_s)
      .def_readonly("lead_max_range_m", &ms::RadarParams::lead_max_range_m);
  m.attr("RADAR_SLOTS") = ms::RadarModel::kSlots;
}
