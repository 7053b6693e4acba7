// Python binding of MiddlewayPipeline (pybind11): middleway_controller.pipeline. The SUMO
// study runs one pipeline per controlled vehicle through it; the bag test compares it with
// the nodelet chain.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "middleway_controller/core/middleway_pipeline.h"
#include "middleway_controller/core/params.h"

namespace py = pybind11;
namespace mc = middleway_controller;

namespace {
constexpr const char* kNodes[] = {"estimator", "selector", "controller"};

// Visitors of the core/params.h tables: read into a dict, or set one parameter by name.
struct ParamDict {
  py::dict out;
  void real(const char* name, double v, double, double) { out[name] = v; }
  void count(const char* name, std::size_t v, long long, long long) { out[name] = v; }
  void flag(const char* name, bool v) { out[name] = v; }
};

struct ParamSetter {
  std::string name;
  py::object value;
  bool found = false;
  void real(const char* n, double& f, double, double) {
    if (name == n) f = value.cast<double>(), found = true;
  }
  void count(const char* n, std::size_t& f, long long, long long) {
    if (name != n) return;
    const long long v = value.cast<long long>();
    if (v < 0) throw py::value_error("parameter '" + name + "' = " + std::to_string(v) + ": must be a whole number >= 0");
    f = static_cast<std::size_t>(v), found = true;
  }
  void flag(const char* n, bool& f) {
    if (name == n) f = value.cast<bool>(), found = true;
  }
};

template <class C, class V>  // C: [const] MiddlewayPipelineConfig
void visitNode(C& c, const std::string& node, V& v) {
  if (node == "estimator") {
    mc::visitEstimatorParams(c.estimator, v);
  } else if (node == "selector") {
    mc::visitSelectorParams(c.selector, v);
  } else if (node == "controller") {
    mc::visitControllerParams(c.controller, v);
  } else {
    throw py::key_error("unknown node '" + node + "' (estimator, selector, controller)");
  }
}
}  // namespace

PYBIND11_MODULE(pipeline, m) {
  m.doc() = "The middleway chain (estimator, selector, ramp, P, barrier, low-speed rules, forward-collision warning) for one vehicle, ROS-free";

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

  // The config by the nodelets' parameter names (the tables of core/params.h: one name, one
  // default, one range), per nodelet: cfg.set("controller", "kp", 0.9), cfg.get(...),
  // cfg.params() -> {"estimator": {...}, "selector": {...}, "controller": {...}}.
  py::class_<mc::MiddlewayPipelineConfig>(m, "Config")
      .def(py::init<>())
      .def("params",
           [](const mc::MiddlewayPipelineConfig& c) {
             py::dict out;
             for (const char* node : kNodes) {
               ParamDict d;
               visitNode(c, node, d);
               out[node] = d.out;
             }
             return out;
           })
      .def("get",
           [](const mc::MiddlewayPipelineConfig& c, const std::string& node, const std::string& name) {
             ParamDict d;
             visitNode(c, node, d);
             if (!d.out.contains(name.c_str())) throw py::key_error(node + " has no parameter '" + name + "'");
             return py::object(d.out[name.c_str()]);
           },
           py::arg("node"), py::arg("name"))
      .def("set",
           [](mc::MiddlewayPipelineConfig& c, const std::string& node, const std::string& name, py::object value) {
             ParamSetter s{name, value};
             visitNode(c, node, s);
             if (!s.found) throw py::key_error(node + " has no parameter '" + name + "'");
           },
           py::arg("node"), py::arg("name"), py::arg("value"))
      .def("validate", [](const mc::MiddlewayPipelineConfig& c) { return c.validate().errors(); },
           "the range violations (empty: valid)")
      // Shortcuts used by the SUMO study (the same fields as the parameters above).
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
      .def_readonly("rejected_nonfinite", &mc::PipelineState::rejected_nonfinite)
      .def_readonly("fcw", &mc::PipelineState::fcw)
      .def_readonly("fcw_reason", &mc::PipelineState::fcw_reason)
      .def_readonly("fcw_ttc_s", &mc::PipelineState::fcw_ttc_s)
      .def_readonly("hold_back", &mc::PipelineState::hold_back)
      .def_readonly("hold_back_reason", &mc::PipelineState::hold_back_reason)
      .def_readonly("standstill_hold", &mc::PipelineState::standstill_hold)
      .def_readonly("starting_off", &mc::PipelineState::starting_off)
      .def_property_readonly("mode_name", [](const mc::PipelineState& st) { return std::string(mc::modeName(st.mode)); });

  py::class_<mc::MiddlewayPipeline>(m, "Pipeline")
      .def(py::init([](const mc::MiddlewayPipelineConfig& c) {
             // As the nodelets at start: a parameter out of its range is refused, naming it.
             const middleway::ParamCheck check = c.validate();
             if (!check.ok()) throw py::value_error("invalid pipeline config: " + check.message());
             return mc::MiddlewayPipeline(c);
           }),
           py::arg("config") = mc::MiddlewayPipelineConfig{})
      .def_property_readonly("config", &mc::MiddlewayPipeline::config)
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
