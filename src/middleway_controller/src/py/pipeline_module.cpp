// Python binding of MiddlewayPipeline (pybind11): middleway_controller.pipeline. The SUMO
// study runs one pipeline per controlled vehicle through it; the bag test compares it with
// the nodelet chain.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "middleway_controller/core/middleway_pipeline.h"

namespace py = pybind11;
namespace mc = middleway_controller;

PYBIND11_MODULE(pipeline, m) {
  m.doc() = "The middleway chain (estimator, selector, ramp, P, barrier) for one vehicle, ROS-free";

  py::enum_<mc::Mode>(m, "Mode")
      .value("DISENGAGED", mc::Mode::kDisengaged)
      .value("NORMAL", mc::Mode::kNormal)
      .value("VSL", mc::Mode::kVsl)
      .value("MIDDLEWAY", mc::Mode::kMiddleway)
      .value("CBF", mc::Mode::kCbf);
  py::enum_<mc::DriveMode>(m, "DriveMode")
      .value("NORMAL", mc::DriveMode::kNormal)
      .value("SPORT", mc::DriveMode::kSport)
      .value("ECO", mc::DriveMode::kEco);

  py::class_<mc::RadarTrackObservation>(m, "RadarTrack")
      .def(py::init<>())
      .def_readwrite("index", &mc::RadarTrackObservation::index)
      .def_readwrite("valid", &mc::RadarTrackObservation::valid_flag)
      .def_readwrite("new_track", &mc::RadarTrackObservation::new_track)
      .def_readwrite("long_dist_m", &mc::RadarTrackObservation::long_dist_m)
      .def_readwrite("lat_dist_m", &mc::RadarTrackObservation::lat_dist_m)
      .def_readwrite("rel_speed_mps", &mc::RadarTrackObservation::rel_speed_mps)
      .def_readwrite("score", &mc::RadarTrackObservation::score);

  py::class_<mc::MiddlewayPipelineConfig>(m, "Config")
      .def(py::init<>())
      .def_readwrite("estimator_max_ego_age_s", &mc::MiddlewayPipelineConfig::estimator_max_ego_age_s)
      .def_readwrite("max_cruise_age_s", &mc::MiddlewayPipelineConfig::max_cruise_age_s)
      .def_readwrite("max_radar_age_s", &mc::MiddlewayPipelineConfig::max_radar_age_s)
      .def_readwrite("max_vsl_age_s", &mc::MiddlewayPipelineConfig::max_vsl_age_s)
      .def_readwrite("max_ego_age_s", &mc::MiddlewayPipelineConfig::max_ego_age_s)
      .def_property("window_s", [](const mc::MiddlewayPipelineConfig& c) { return c.estimator.window_s; },
                    [](mc::MiddlewayPipelineConfig& c, double v) { c.estimator.window_s = v; })
      .def_property("min_observations", [](const mc::MiddlewayPipelineConfig& c) { return c.estimator.min_observations; },
                    [](mc::MiddlewayPipelineConfig& c, std::size_t v) { c.estimator.min_observations = v; })
      .def_property("accel_min_mps2", [](const mc::MiddlewayPipelineConfig& c) { return c.controller.limits.accel_min_mps2; },
                    [](mc::MiddlewayPipelineConfig& c, double v) { c.controller.limits.accel_min_mps2 = v; })
      .def_property("accel_max_mps2", [](const mc::MiddlewayPipelineConfig& c) { return c.controller.limits.accel_max_mps2; },
                    [](mc::MiddlewayPipelineConfig& c, double v) { c.controller.limits.accel_max_mps2 = v; })
      .def_property_readonly("cbf_t_min_s", [](const mc::MiddlewayPipelineConfig& c) { return c.controller.cbf.t_min_s; })
      .def_property_readonly("cbf_s_min_m", [](const mc::MiddlewayPipelineConfig& c) { return c.controller.cbf.s_min_m; });

  py::class_<mc::PipelineState>(m, "State")
      .def_readonly("t_s", &mc::PipelineState::t_s)
      .def_readonly("mode", &mc::PipelineState::mode)
      .def_readonly("engaged", &mc::PipelineState::engaged)
      .def_readonly("drive_mode", &mc::PipelineState::drive_mode)
      .def_readonly("v_ego_mps", &mc::PipelineState::v_ego_mps)
      .def_readonly("v_pr_valid", &mc::PipelineState::v_pr_valid)
      .def_readonly("v_pr_mps", &mc::PipelineState::v_pr_mps)
      .def_readonly("num_observations", &mc::PipelineState::num_observations)
      .def_readonly("vsl_valid", &mc::PipelineState::vsl_valid)
      .def_readonly("v_vsl_mps", &mc::PipelineState::v_vsl_mps)
      .def_readonly("v_set_mps", &mc::PipelineState::v_set_mps)
      .def_readonly("v_offset_mps", &mc::PipelineState::v_offset_mps)
      .def_readonly("v_mid_mps", &mc::PipelineState::v_mid_mps)
      .def_readonly("v_des_mps", &mc::PipelineState::v_des_mps)
      .def_readonly("v_ramp_mps", &mc::PipelineState::v_ramp_mps)
      .def_readonly("u_nom_mps2", &mc::PipelineState::u_nom_mps2)
      .def_readonly("u_safe_mps2", &mc::PipelineState::u_safe_mps2)
      .def_readonly("u_tg_mps2", &mc::PipelineState::u_tg_mps2)
      .def_readonly("u_ca_mps2", &mc::PipelineState::u_ca_mps2)
      .def_readonly("u_mps2", &mc::PipelineState::u_mps2)
      .def_readonly("lead_valid", &mc::PipelineState::lead_valid)
      .def_readonly("lead_stale_propagated", &mc::PipelineState::lead_stale_propagated)
      .def_readonly("gap_m", &mc::PipelineState::gap_m)
      .def_readonly("v_lead_mps", &mc::PipelineState::v_lead_mps)
      .def_readonly("lead_age_s", &mc::PipelineState::lead_age_s)
      .def_readonly("stale_ego", &mc::PipelineState::stale_ego)
      .def_readonly("stale_cruise", &mc::PipelineState::stale_cruise)
      .def_readonly("stale_radar", &mc::PipelineState::stale_radar)
      .def_readonly("stale_vsl", &mc::PipelineState::stale_vsl)
      .def_readonly("stale_lead", &mc::PipelineState::stale_lead)
      .def_readonly("command_published", &mc::PipelineState::command_published)
      .def_readonly("rejected_nonfinite", &mc::PipelineState::rejected_nonfinite);

  py::class_<mc::MiddlewayPipeline>(m, "Pipeline")
      .def(py::init<mc::MiddlewayPipelineConfig>(), py::arg("config") = mc::MiddlewayPipelineConfig{})
      .def("add_cruise",
           [](mc::MiddlewayPipeline& p, double t_s, bool controls_allowed, double set_speed_mps) {
             return p.addCruise({t_s, controls_allowed, set_speed_mps});
           },
           py::arg("t_s"), py::arg("controls_allowed"), py::arg("set_speed_mps"))
      .def("add_vsl",
           [](mc::MiddlewayPipeline& p, double t_s, bool valid, bool in_corridor, double posted_limit_mps) {
             return p.addVsl({t_s, valid, in_corridor, posted_limit_mps});
           },
           py::arg("t_s"), py::arg("valid"), py::arg("in_corridor"), py::arg("posted_limit_mps"))
      .def("add_lead",
           [](mc::MiddlewayPipeline& p, double t_s, bool valid, double distance_m, double rel_speed_mps) {
             return p.addLead({t_s, valid, distance_m, rel_speed_mps});
           },
           py::arg("t_s"), py::arg("valid"), py::arg("distance_m"), py::arg("rel_speed_mps"))
      .def("add_radar_cycle",
           [](mc::MiddlewayPipeline& p, double t_s, const std::vector<mc::RadarTrackObservation>& tracks) {
             const auto e = p.addRadarCycle(t_s, tracks);
             return py::make_tuple(e.v_pr_mps ? py::cast(*e.v_pr_mps) : py::none(), e.num_observations);
           },
           py::arg("t_s"), py::arg("tracks"), "returns (v_pr_mps or None, num_observations)")
      .def("add_vehicle_state",
           [](mc::MiddlewayPipeline& p, double t_s, double v_ego_mps, mc::DriveMode mode, std::optional<double> now_s) {
             return now_s ? p.addVehicleState(t_s, v_ego_mps, mode, *now_s) : p.addVehicleState(t_s, v_ego_mps, mode);
           },
           py::arg("t_s"), py::arg("v_ego_mps"), py::arg("drive_mode"), py::arg("now_s") = py::none(),
           "one cycle; None when the sample is rejected (non-finite)")
      .def("watchdog", &mc::MiddlewayPipeline::watchdog, py::arg("now_s"))
      .def("reset", &mc::MiddlewayPipeline::reset)
      .def("rejected_nonfinite", &mc::MiddlewayPipeline::rejectedNonFinite);
}
