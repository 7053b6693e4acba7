// Python binding (pybind11): middleway_sim.fleet. RadarParams (the radar model's one set of
// constants) and Fleet: all controlled vehicles of a SUMO run in one call per step, fed with
// libsumo's subscription results as they come (a dict of vehicle -> {variable: value}), so the
// per-vehicle work is C++ (RadarModel, MiddlewayPipeline) and Python only sends the commands.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <deque>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "middleway_sim/core/fleet.h"

namespace py = pybind11;
namespace ms = middleway_sim;
namespace mc = middleway_controller;

namespace {

double asDouble(PyObject* o, const char* what) {
  const double v = PyFloat_AsDouble(o);
  if (v == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  (void)what;
  return v;
}

// libsumo's variable ids of the values the fleet reads (libsumo.constants), given once.
struct VarIds {
  int position, speed, acceleration, road_id, leader, follower;
};

class PyFleet {
 public:
  PyFleet(const ms::FleetConfig& cfg, const VarIds& vars, py::object speed_of, std::string visible_roads,
          std::string sampled_roads)
      : fleet_(cfg), speed_of_(std::move(speed_of)), visible_roads_(std::move(visible_roads)),
        sampled_roads_(std::move(sampled_roads)) {
    keys_ = {py::int_(vars.position), py::int_(vars.speed), py::int_(vars.acceleration),
             py::int_(vars.road_id), py::int_(vars.leader), py::int_(vars.follower)};
  }

  int add(const std::string& name, double length_m, bool controlled, unsigned seed) {
    if (id_of_.count(name)) throw py::value_error("fleet: vehicle '" + name + "' added twice");
    const int id = fleet_.addVehicle(length_m, controlled, seed);
    names_.push_back(name);
    id_of_.emplace(std::string_view(names_.back()), id);
    py_names_.push_back(py::str(name));
    index_of_.push_back(-1);
    return id;
  }

  void remove(const std::string& name) {
    const auto it = id_of_.find(name);
    if (it != id_of_.end()) fleet_.removeControlled(it->second);
  }

  // One step. state: libsumo's getAllSubscriptionResults(); limits_mps per gantry (NaN: none).
  // Returns (names, speeds) of the controlled vehicles to command, their pipeline states when
  // keep_states, and with sample the (x, v) arrays of the vehicles on the sampled roads.
  py::tuple step(double stamp_s, py::dict state, const std::vector<double>& limits_mps, bool keep_states, bool sample) {
    traffic_.clear();
    controlled_.clear();
    main_x_.clear();
    main_v_.clear();
    for (int i : touched_) index_of_[i] = -1;
    touched_.clear();
    PyObject *key, *sub;
    Py_ssize_t pos = 0;
    struct Pending { int traffic_index; PyObject* leader; PyObject* follower; };
    std::vector<Pending> pending;
    while (PyDict_Next(state.ptr(), &pos, &key, &sub)) {
      Py_ssize_t n = 0;
      const char* s = PyUnicode_AsUTF8AndSize(key, &n);
      if (!s) throw py::error_already_set();
      const auto it = id_of_.find(std::string_view(s, std::size_t(n)));
      if (it == id_of_.end()) continue;  // not added (not one of the run's departures)
      PyObject* p = PyDict_GetItem(sub, keys_[0].ptr());
      PyObject* v = PyDict_GetItem(sub, keys_[1].ptr());
      PyObject* a = PyDict_GetItem(sub, keys_[2].ptr());
      PyObject* r = PyDict_GetItem(sub, keys_[3].ptr());
      if (!p || !v || !a || !r || !PyTuple_Check(p) || PyTuple_GET_SIZE(p) < 2)
        throw py::value_error("fleet: vehicle '" + std::string(s, std::size_t(n)) +
                              "' lacks position/speed/acceleration/road in the subscription");
      ms::FleetTrafficVehicle t;
      t.id = it->second;
      t.x_m = asDouble(PyTuple_GET_ITEM(p, 0), "x");
      t.y_m = asDouble(PyTuple_GET_ITEM(p, 1), "y");
      t.speed_mps = asDouble(v, "speed");
      t.accel_mps2 = asDouble(a, "acceleration");
      const char* road = PyUnicode_AsUTF8(r);
      if (!road) throw py::error_already_set();
      // by the road's first character: e.g. main line and its junctions, not the ramps
      t.radar_visible = road[0] != 0 && visible_roads_.find(road[0]) != std::string::npos;
      if (sample && road[0] != 0 && sampled_roads_.find(road[0]) != std::string::npos) {
        main_x_.push_back(t.x_m);
        main_v_.push_back(t.speed_mps);
      }
      index_of_[t.id] = int(traffic_.size());
      touched_.push_back(t.id);
      if (fleet_.isControlled(t.id))
        pending.push_back({int(traffic_.size()), PyDict_GetItem(sub, keys_[4].ptr()), PyDict_GetItem(sub, keys_[5].ptr())});
      traffic_.push_back(t);
    }
    for (const Pending& pd : pending) {
      ms::FleetControlledInput c;
      c.traffic_index = pd.traffic_index;
      std::string lead_name;
      double lead_dist = 0.0;
      if (neighbour(pd.leader, &lead_name, &lead_dist)) {
        c.leader_valid = true;
        c.leader_gap_m = lead_dist;
        c.leader_index = indexOf(lead_name);
        if (c.leader_index < 0) c.leader_speed_mps = speed_of_(lead_name).cast<double>();
      }
      std::string fol_name;
      double fol_dist = 0.0;
      if (neighbour(pd.follower, &fol_name, &fol_dist)) c.follower_index = indexOf(fol_name);
      controlled_.push_back(c);
    }
    const auto cmds = fleet_.step(stamp_s, traffic_, controlled_, limits_mps, keep_states);
    py::list names, speeds, states;
    drivers_ = py::list();
    for (const auto& c : cmds) {
      names.append(py_names_[c.id]);
      speeds.append(c.speed_mps);
      if (c.driver) drivers_.append(py_names_[c.id]);
      if (keep_states) states.append(py::cast(*c.state));
    }
    py::object st = keep_states ? py::object(states) : py::object(py::none());
    py::object xs = py::none(), vs = py::none();
    if (sample) {
      xs = py::array_t<double>(py::ssize_t(main_x_.size()), main_x_.data());
      vs = py::array_t<double>(py::ssize_t(main_v_.size()), main_v_.data());
    }
    return py::make_tuple(names, speeds, st, xs, vs);
  }

  ms::Fleet fleet_;
  py::list drivers_;  // the last step's controlled vehicles that their driver has taken over

 private:
  // A subscription's (id, distance) of the leader/follower; "" (or None) means none.
  static bool neighbour(PyObject* o, std::string* name, double* dist) {
    if (!o || o == Py_None || !PyTuple_Check(o) || PyTuple_GET_SIZE(o) < 2) return false;
    Py_ssize_t n = 0;
    const char* s = PyUnicode_AsUTF8AndSize(PyTuple_GET_ITEM(o, 0), &n);
    if (!s) throw py::error_already_set();
    if (n == 0) return false;
    name->assign(s, std::size_t(n));
    *dist = asDouble(PyTuple_GET_ITEM(o, 1), "distance");
    return true;
  }
  int indexOf(const std::string& name) const {
    const auto it = id_of_.find(name);
    return it == id_of_.end() ? -1 : index_of_[it->second];
  }

  py::object speed_of_;
  std::string visible_roads_, sampled_roads_;  // first characters of the roads that count
  std::vector<py::int_> keys_;
  std::deque<std::string> names_;  // stable storage for the map's keys
  std::unordered_map<std::string_view, int> id_of_;
  std::vector<py::str> py_names_;
  std::vector<int> index_of_;      // id -> index in this step's traffic, -1 when absent
  std::vector<int> touched_;
  std::vector<ms::FleetTrafficVehicle> traffic_;
  std::vector<ms::FleetControlledInput> controlled_;
  std::vector<double> main_x_, main_v_;
};

}  // namespace

PYBIND11_MODULE(fleet, m) {
  m.doc() = "middleway_sim's RAV4 radar model and many MiddlewayPipelines in one call per simulator step";
  // the states are middleway_controller.pipeline.State
  py::module_::import("middleway_controller.pipeline");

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

  py::class_<PyFleet>(m, "Fleet")
      .def(py::init([](int drive_mode, double set_speed_mps, double step_s, double radar_period_s,
                       double sim_lane_width_m, double leftmost_lane_y_m, double min_gap_m,
                       double paper_rule_tol_mps, double hard_brake_mps2, double headway_min_speed_mps,
                       double driver_reaction_s, py::dict var_ids, py::object speed_of, std::string visible_roads,
                       std::string sampled_roads) {
             ms::FleetConfig c;
             if (drive_mode < 0 || drive_mode > 2) throw py::value_error("drive_mode must be 0, 1 or 2");
             c.drive_mode = mc::DriveMode(drive_mode);
             c.set_speed_mps = set_speed_mps;
             c.step_s = step_s;
             c.radar_period_s = radar_period_s;
             c.sim_lane_width_m = sim_lane_width_m;
             c.leftmost_lane_y_m = leftmost_lane_y_m;
             c.min_gap_m = min_gap_m;
             c.paper_rule_tol_mps = paper_rule_tol_mps;
             c.hard_brake_mps2 = hard_brake_mps2;
             c.headway_min_speed_mps = headway_min_speed_mps;
             c.driver_reaction_s = driver_reaction_s;
             VarIds v{var_ids["position"].cast<int>(), var_ids["speed"].cast<int>(),
                      var_ids["acceleration"].cast<int>(), var_ids["road_id"].cast<int>(),
                      var_ids["leader"].cast<int>(), var_ids["follower"].cast<int>()};
             try {
               return new PyFleet(c, v, std::move(speed_of), std::move(visible_roads), std::move(sampled_roads));
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("drive_mode"), py::arg("set_speed_mps"), py::arg("step_s"), py::arg("radar_period_s"),
           py::arg("sim_lane_width_m"), py::arg("leftmost_lane_y_m"), py::arg("min_gap_m"),
           py::arg("paper_rule_tol_mps"), py::arg("hard_brake_mps2"), py::arg("headway_min_speed_mps"),
           py::arg("driver_reaction_s") = ms::FleetConfig{}.driver_reaction_s, py::arg("var_ids"), py::arg("speed_of"), py::arg("visible_roads"), py::arg("sampled_roads"),
           "visible_roads: first characters of the road ids whose vehicles the radar sees; "
           "sampled_roads: those of the roads sampled for the all-vehicle metrics")
      .def("add", &PyFleet::add, py::arg("name"), py::arg("length_m"), py::arg("controlled"), py::arg("seed") = 0u,
           "a departed vehicle (controlled: a pipeline and a radar seeded with seed)")
      .def("remove", &PyFleet::remove, py::arg("name"), "an arrived vehicle: its pipeline goes")
      .def("set_gantries", [](PyFleet& f, std::vector<double> xs) { f.fleet_.setGantries(std::move(xs)); })
      .def("lane_of", [](const PyFleet& f, double y) { return f.fleet_.laneOf(y); })
      .def("step", &PyFleet::step, py::arg("stamp_s"), py::arg("state"), py::arg("limits_mps"),
           py::arg("keep_states") = false, py::arg("sample") = false,
           "one step: (names, next speeds, states or None, x or None, v or None)")
      .def_property_readonly("drivers", [](const PyFleet& f) { return f.drivers_; },
                             "the last step's controlled vehicles whose driver has taken over (the warning on "
                             "for driver_reaction_s): the simulator's own driver model drives them")
      .def_property_readonly("metrics", [](const PyFleet& f) {
        const ms::FleetMetrics& m = f.fleet_.metrics();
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
        return d;
      });
}
