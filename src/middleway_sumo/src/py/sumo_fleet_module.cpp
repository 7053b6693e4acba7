// Python binding (pybind11): middleway_sumo.sumo_fleet. Run: one SUMO run with its controlled
// vehicles through libsumo's C++ API (core/sumo_fleet.h), two calls per step (advance, control),
// plus the few libsumo calls the scenarios and the collision log need around it. The Python
// libsumo module must not drive SUMO in the same process while a Run is open: they are two
// copies of SUMO.
#include <libsumo/libsumo.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "middleway_sumo/core/sumo_fleet.h"

namespace py = pybind11;
namespace mw = middleway_sumo;
namespace ms = middleway_sim;
namespace mc = middleway_controller;

namespace {

py::array_t<double> array(const std::vector<double>& v) { return py::array_t<double>(py::ssize_t(v.size()), v.data()); }

}  // namespace

PYBIND11_MODULE(sumo_fleet, m) {
  m.doc() = "one SUMO run (libsumo's C++ API) with middleway_sim's fleet of controlled vehicles";
  py::module_::import("middleway_controller.pipeline");  // the states are middleway_controller.pipeline.State
  py::register_exception<libsumo::TraCIException>(m, "TraCIException", PyExc_RuntimeError);
  py::register_exception<libsumo::FatalTraCIError>(m, "FatalTraCIError", PyExc_RuntimeError);

  m.def("radar_seed", &mw::radarSeed, py::arg("run_seed"), py::arg("vehicle_id"),
        "a controlled vehicle's radar seed: CRC-32 of '<run seed>/<vehicle id>'");
  m.def("sumo_checks_wanted",
        [](const std::unordered_set<std::string>& acceleration_edges,
           const std::unordered_map<std::string, std::string>& exit_of, int main_lanes, const std::string& road,
           int model_lane, const std::string& destination) {
          mw::RoadRules r{acceleration_edges, exit_of, main_lanes};
          return mw::sumoChecksWanted(r, road, model_lane, destination);
        },
        py::arg("acceleration_edges"), py::arg("exit_of"), py::arg("main_lanes"), py::arg("road"),
        py::arg("model_lane"), py::arg("destination"),
        "where SUMO's own checks drive a controlled vehicle (an acceleration lane, the edge before its off-ramp)");

  m.def("check_controller_params",
        [](const std::map<std::string, double>& controller_params) {
          mc::MiddlewayPipelineConfig c;
          return c.applyOverrides(controller_params).message();
        },
        py::arg("controller_params"),
        "'' when Run accepts these controller_params ('<nodelet>/<parameter>': value), else why not");

  py::class_<mw::SumoFleetRun>(m, "Run")
      .def(py::init([](std::vector<std::string> sumo_args, std::string leftmost_lane, int drive_mode,
                       double set_speed_mps, double step_s, double radar_period_s, double min_gap_m,
                       double paper_rule_tol_mps, double hard_brake_mps2, double headway_min_speed_mps,
                       double driver_reaction_s, std::string controlled_type_prefix, std::string visible_roads,
                       std::string sampled_roads, std::unordered_set<std::string> acceleration_edges,
                       std::unordered_map<std::string, std::string> exit_of, int main_lanes,
                       std::string arrival_marker, std::string ramp_type_id,
                       std::map<std::string, double> merged_lc_params,
                       std::vector<std::string> head_edges, std::vector<std::optional<double>> head_tau_s,
                       double head_interval_s,
                       double lead_range_m, double follower_range_m, double yield_range_m,
                       int speed_mode_barrier, int speed_mode_merge, int run_seed,
                       std::map<std::string, double> controller_params) {
             if (drive_mode < 0 || drive_mode > 2) throw py::value_error("drive_mode must be 0, 1 or 2");
             mw::SumoFleetConfig c;
             // a design variant of the car's laws (the default: none, the car's own numbers)
             const middleway::ParamCheck overrides = c.fleet.pipeline.applyOverrides(controller_params);
             if (!overrides.ok()) throw py::value_error("controller_params: " + overrides.message());
             c.fleet.drive_mode = mc::DriveMode(drive_mode);
             c.fleet.set_speed_mps = set_speed_mps;
             c.fleet.step_s = step_s;
             c.fleet.radar_period_s = radar_period_s;
             c.fleet.min_gap_m = min_gap_m;
             c.fleet.paper_rule_tol_mps = paper_rule_tol_mps;
             c.fleet.hard_brake_mps2 = hard_brake_mps2;
             c.fleet.headway_min_speed_mps = headway_min_speed_mps;
             c.fleet.driver_reaction_s = driver_reaction_s;
             c.sumo_args = std::move(sumo_args);
             c.leftmost_lane = std::move(leftmost_lane);
             c.controlled_type_prefix = std::move(controlled_type_prefix);
             c.visible_roads = std::move(visible_roads);
             c.sampled_roads = std::move(sampled_roads);
             c.roads = {std::move(acceleration_edges), std::move(exit_of), main_lanes};
             c.arrival_marker = std::move(arrival_marker);
             c.ramp_type_id = std::move(ramp_type_id);
             c.merged_lc_params = std::move(merged_lc_params);
             c.head_edges = std::move(head_edges);
             c.head_tau_s = std::move(head_tau_s);
             c.head_interval_s = head_interval_s;
             c.lead_range_m = lead_range_m;
             c.follower_range_m = follower_range_m;
             c.yield_range_m = yield_range_m;
             c.speed_mode_barrier = speed_mode_barrier;
             c.speed_mode_merge = speed_mode_merge;
             c.run_seed = run_seed;
             try {
               return new mw::SumoFleetRun(std::move(c));
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("sumo_args"), py::arg("leftmost_lane"), py::arg("drive_mode"), py::arg("set_speed_mps"),
           py::arg("step_s"), py::arg("radar_period_s"), py::arg("min_gap_m"), py::arg("paper_rule_tol_mps"),
           py::arg("hard_brake_mps2"), py::arg("headway_min_speed_mps"),
           py::arg("driver_reaction_s") = ms::FleetConfig{}.driver_reaction_s,
           py::arg("controlled_type_prefix") = mw::SumoFleetConfig{}.controlled_type_prefix,
           py::arg("visible_roads") = mw::SumoFleetConfig{}.visible_roads,
           py::arg("sampled_roads") = mw::SumoFleetConfig{}.sampled_roads,
           py::arg("acceleration_edges") = std::unordered_set<std::string>{},
           py::arg("exit_of") = std::unordered_map<std::string, std::string>{},
           py::arg("main_lanes") = mw::RoadRules{}.main_lanes, py::arg("arrival_marker") = std::string(),
           py::arg("ramp_type_id") = std::string(), py::arg("merged_lc_params") = std::map<std::string, double>{},
           py::arg("head_edges") = std::vector<std::string>{}, py::arg("head_tau_s") = std::vector<std::optional<double>>{},
           py::arg("head_interval_s") = mw::SumoFleetConfig{}.head_interval_s,
           py::arg("lead_range_m"), py::arg("follower_range_m"),
           py::arg("yield_range_m") = mw::SumoFleetConfig{}.yield_range_m,
           py::arg("speed_mode_barrier") = mw::SumoFleetConfig{}.speed_mode_barrier,
           py::arg("speed_mode_merge") = mw::SumoFleetConfig{}.speed_mode_merge, py::arg("run_seed") = 1,
           py::arg("controller_params") = std::map<std::string, double>{},
           "starts SUMO with sumo_args (one Run per process); the lane geometry is read from leftmost_lane")
      .def("close", &mw::SumoFleetRun::close, "ends SUMO (idempotent)")
      .def("set_gantries", &mw::SumoFleetRun::setGantries, py::arg("gantry_x_m"))
      .def("advance", &mw::SumoFleetRun::advance, "one SUMO step, departures, arrivals, collisions: SUMO's time")
      .def("control",
           [](mw::SumoFleetRun& r, double stamp_s, const std::vector<double>& limits_mps, bool sample,
              bool keep_states) {
             r.control(stamp_s, limits_mps, sample, keep_states);
             py::object xs = py::none(), vs = py::none(), trace = py::none();
             if (sample) {
               xs = array(r.sampleX());
               vs = array(r.sampleV());
             }
             if (keep_states) {
               py::list l;
               for (const auto& c : r.controlled())
                 l.append(py::make_tuple(r.name(c.id), c.x_m, c.speed_mps, *c.command->state));
               trace = l;
             }
             return py::make_tuple(py::int_(r.controlled().size()), xs, vs, trace);
           },
           py::arg("stamp_s"), py::arg("limits_mps"), py::arg("sample") = false, py::arg("keep_states") = false,
           "the step's control: (controlled vehicles commanded, x or None, v or None of the sampled roads, "
           "[(id, x, v, state)] or None)")
      .def_property_readonly("any_controlled", &mw::SumoFleetRun::anyControlled)
      .def("lane_of", [](const mw::SumoFleetRun& r, double y) { return r.fleet().laneOf(y); },
           "the model lane (1 = leftmost) of a lateral position")
      .def_property_readonly("drivers",
                             [](const mw::SumoFleetRun& r) {
                               py::list l;
                               for (const auto& c : r.controlled())
                                 if (c.command->driver) l.append(r.name(c.id));
                               return l;
                             },
                             "the last step's controlled vehicles whose driver has taken over")
      .def_property_readonly("metrics",
                             [](const mw::SumoFleetRun& r) {
                               const ms::FleetMetrics& m = r.fleet().metrics();
                               py::dict d;
                               d["mode_steps"] = std::vector<std::uint64_t>(m.mode_steps.begin(), m.mode_steps.end());
                               d["paper_below"] = m.paper_below;
                               d["paper_at"] = m.paper_at;
                               d["paper_above"] = m.paper_above;
                               d["ctrl_steps"] = m.ctrl_steps;
                               d["ctrl_compliant"] = m.ctrl_compliant;
                               d["min_gap_m"] = m.min_gap_m;
                               d["min_headway_s"] = m.min_headway_s;
                               d["fcw_events"] = m.fcw_events;
                               d["hard_brakes_behind"] = m.hard_brakes_behind;
                               d["driver_takeovers"] = m.driver_takeovers;
                               d["driver_steps"] = m.driver_steps;
                               d["radar_lead_steps"] = m.radar_lead_steps;
                               return d;
                             },
                             "the controlled vehicles' per-step metrics (middleway_sim::FleetMetrics)")
      .def_property_readonly("counts",
                             [](const mw::SumoFleetRun& r) {
                               const mw::SumoFleetCounts& c = r.counts();
                               py::dict d;
                               d["collisions"] = c.collisions;
                               d["teleports"] = c.teleports;
                               d["arrived"] = c.arrived;
                               d["arrived_end"] = c.arrived_end;
                               d["travel_time_sum_s"] = c.travel_time_sum_s;
                               d["travel_time_n"] = c.travel_time_n;
                               d["yield_steps"] = c.yield_steps;
                               return d;
                             })
      .def_property_readonly("cost",
                             [](const mw::SumoFleetRun& r) {
                               const mw::SumoFleetCost& c = r.cost();
                               py::dict d;
                               d["sumo_step_s"] = c.sumo_step_s;
                               d["bookkeeping_s"] = c.bookkeeping_s;
                               d["fetch_s"] = c.fetch_s;
                               d["neighbours_s"] = c.neighbours_s;
                               d["fleet_s"] = c.fleet_s;
                               d["command_s"] = c.command_s;
                               d["metrics_fetch_s"] = c.metrics_fetch_s;
                               d["steps"] = c.steps;
                               d["control_steps"] = c.control_steps;
                               d["fetched_vehicle_steps"] = c.fetched_vehicle_steps;
                               d["controlled_vehicle_steps"] = c.controlled_vehicle_steps;
                               return d;
                             },
                             "CPU time per part (s) and the counts they were spent on")
      .def_property_readonly("last_collisions",
                             [](const mw::SumoFleetRun& r) {
                               py::list l;
                               for (const auto& c : r.lastCollisions()) {
                                 py::dict d;
                                 d["collider"] = c.collider;
                                 d["victim"] = c.victim;
                                 d["collider_type"] = c.collider_type;
                                 d["victim_type"] = c.victim_type;
                                 d["type"] = c.type;
                                 d["lane"] = c.lane;
                                 d["collider_speed_mps"] = c.collider_speed_mps;
                                 d["victim_speed_mps"] = c.victim_speed_mps;
                                 d["pos_m"] = c.pos_m;
                                 l.append(d);
                               }
                               return l;
                             },
                             "the last step's collisions (libsumo's records)")
      // Diagnostics and scenario set-up: plain libsumo calls on the open run.
      .def("snapshot",
           [](const mw::SumoFleetRun&, double lead_range_m) {
             py::dict d;
             for (const std::string& vid : libsumo::Vehicle::getIDList()) {
               const auto lead = libsumo::Vehicle::getLeader(vid, lead_range_m);
               d[py::str(vid)] = py::make_tuple(libsumo::Vehicle::getRoadID(vid), libsumo::Vehicle::getPosition(vid).y,
                                                libsumo::Vehicle::getSpeed(vid), lead.first, lead.second);
             }
             return d;
           },
           py::arg("lead_range_m"), "every vehicle: (road, y, speed, SUMO's leader id or '', its gap)")
      .def("vehicle_types",
           [](const mw::SumoFleetRun&, const std::string& id_prefix) {
             py::dict d;
             for (const std::string& vid : libsumo::Vehicle::getIDList()) {
               if (vid.rfind(id_prefix, 0) != 0) continue;
               d[py::str(vid)] = py::make_tuple(mw::baseType(libsumo::Vehicle::getTypeID(vid)),
                                                libsumo::Vehicle::getRoadID(vid), libsumo::Vehicle::getLaneIndex(vid),
                                                libsumo::Vehicle::getSpeedFactor(vid),
                                                libsumo::Vehicle::getParameter(vid, "laneChangeModel.lcAssertive"),
                                                libsumo::Vehicle::getTau(vid));
             }
             return d;
           },
           py::arg("id_prefix"), "the vehicles whose id starts with id_prefix: (vType built from, road, lane index, speed factor, "
           "the lane-change model's lcAssertive, time gap tau in s)")
      .def("teleports",
           [](const mw::SumoFleetRun&) {
             return py::make_tuple(libsumo::Simulation::getStartingTeleportIDList(),
                                   libsumo::Simulation::getEndingTeleportIDList());
           },
           "the last step's vehicles that began a teleport and those that ended one (SUMO's lists)")
      .def("lane_length", [](const mw::SumoFleetRun&, const std::string& lane) { return libsumo::Lane::getLength(lane); })
      .def("edge_lanes",
           [](const mw::SumoFleetRun&, const std::string& lane) {
             return libsumo::Edge::getLaneNumber(libsumo::Lane::getEdgeID(lane));
           },
           py::arg("lane"), "the number of lanes of a lane's edge")
      .def("add_vehicle",
           [](const mw::SumoFleetRun&, const std::string& vid, const std::string& route, const std::string& type,
              const std::string& depart_lane, const std::string& depart_pos, const std::string& depart_speed) {
             libsumo::Vehicle::add(vid, route, type, "now", depart_lane, depart_pos, depart_speed);
           },
           py::arg("vehicle_id"), py::arg("route"), py::arg("type"), py::arg("depart_lane"), py::arg("depart_pos"),
           py::arg("depart_speed"))
      .def("set_lane_change_mode",
           [](const mw::SumoFleetRun&, const std::string& vid, int mode) { libsumo::Vehicle::setLaneChangeMode(vid, mode); },
           py::arg("vehicle_id"), py::arg("mode"))
      .def("set_signals",
           [](const mw::SumoFleetRun&, const std::string& vid, int signals) { libsumo::Vehicle::setSignals(vid, signals); },
           py::arg("vehicle_id"), py::arg("signals"), "SUMO's signal bits, for the next step (SUMO then computes them again)");
}
