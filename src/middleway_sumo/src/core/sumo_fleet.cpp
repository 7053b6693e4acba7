#include "middleway_sumo/core/sumo_fleet.h"

#include "middleway_common/param_check.h"

#include <libsumo/libsumo.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>

namespace middleway_sumo {

namespace ms = middleway_sim;

namespace {

// libsumo is one simulation per process.
std::atomic<bool> g_open{false};

double cpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// SUMO reads parameters from strings: full precision, no locale
std::string toString(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string baseType(const std::string& type_id) { return type_id.substr(0, type_id.find('@')); }

namespace {

// SUMO's vehicle signal bits (its TraCI documentation; libsumo has no names for them)
constexpr int kBlinkerRight = 1 << 0;
constexpr int kBlinkerLeft = 1 << 1;

bool startsWithOneOf(const std::string& road, const std::string& first_chars) {
  return !road.empty() && first_chars.find(road[0]) != std::string::npos;
}

// Checks every parameter (before SUMO starts, so a bad one starts nothing), starts SUMO and
// fills the fleet's lane geometry from the network.
SumoFleetConfig started(SumoFleetConfig c) {
  middleway::ParamCheck check;
  check.range("lead_range_m", c.lead_range_m, 1.0, 1000.0)
      .range("yield_range_m", c.yield_range_m, 0.0, 1000.0)
      .range("follower_range_m", c.follower_range_m, 1.0, 1000.0)
      .integer("main_lanes", c.roads.main_lanes, 1, 10)
      .integer("speed_mode_barrier", c.speed_mode_barrier, 0, 63)  // SUMO's speed mode: 6 bits
      .integer("speed_mode_merge", c.speed_mode_merge, 0, 63);
  check.require(c.ramp_type_id.empty() == c.merged_lc_params.empty(),
                "ramp_type_id, merged_lc_params: give both or neither");
  for (const auto& [name, value] : c.merged_lc_params) check.finite("merged_lc_params/" + name, value);
  if (!c.head_edges.empty()) {
    check.range("head_interval_s", c.head_interval_s, 1.0, 86400.0);
    check.require(!c.head_tau_s.empty(), "head_edges without head_tau_s");
    for (std::size_t k = 0; k < c.head_tau_s.size(); ++k)
      if (c.head_tau_s[k]) check.range("head_tau_s[" + std::to_string(k) + "]", *c.head_tau_s[k], 0.1, 10.0);
  }
  check.require(!c.head_edges.empty() || c.head_tau_s.empty(), "head_tau_s without head_edges");
  if (!check.ok()) throw std::invalid_argument("SumoFleetRun: " + check.message());
  ms::Fleet{c.fleet};  // the fleet's own checks (the lane geometry is refilled from SUMO below)
  if (g_open.exchange(true)) throw std::runtime_error("SumoFleetRun: a SUMO run is already open in this process");
  try {
    libsumo::Simulation::start(c.sumo_args);
    c.fleet.sim_lane_width_m = libsumo::Lane::getWidth(c.leftmost_lane);
    const libsumo::TraCIPositionVector shape = libsumo::Lane::getShape(c.leftmost_lane);
    if (shape.value.empty()) throw std::runtime_error("lane '" + c.leftmost_lane + "' has no shape");
    c.fleet.leftmost_lane_y_m = shape.value.front().y;
    if (!c.ramp_type_id.empty()) {
      const std::vector<std::string> types = libsumo::VehicleType::getIDList();
      if (std::find(types.begin(), types.end(), c.ramp_type_id) == types.end())
        throw std::invalid_argument("SumoFleetRun: vType '" + c.ramp_type_id + "' is not in the run's routes");
    }
    if (!c.head_edges.empty()) {
      const std::vector<std::string> edges = libsumo::Edge::getIDList();
      for (const std::string& e : c.head_edges)
        if (std::find(edges.begin(), edges.end(), e) == edges.end())
          throw std::invalid_argument("SumoFleetRun: head_edges: edge '" + e + "' is not in the network");
    }
  } catch (...) {
    if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
    g_open = false;
    throw;
  }
  return c;
}

ms::Fleet fleetOrClose(const SumoFleetConfig& c) {
  try {
    return ms::Fleet(c.fleet);
  } catch (...) {
    libsumo::Simulation::close();
    g_open = false;
    throw;
  }
}

}  // namespace

bool sumoChecksWanted(const RoadRules& rules, const std::string& road, int model_lane, const std::string& destination) {
  if (rules.acceleration_edges.count(road) && model_lane > rules.main_lanes) return true;
  const auto e = rules.exit_of.find(road);
  return e != rules.exit_of.end() && e->second == destination;
}

unsigned radarSeed(int run_seed, const std::string& vehicle_id) {
  const std::string key = std::to_string(run_seed) + "/" + vehicle_id;
  return unsigned(crc32(0L, reinterpret_cast<const Bytef*>(key.data()), uInt(key.size())));
}

SumoFleetRun::SumoFleetRun(SumoFleetConfig config)
    : config_(started(std::move(config))), fleet_(fleetOrClose(config_)) {
  try {
    for (const std::string& e : libsumo::Edge::getIDList())
      if (!startsWithOneOf(e, config_.visible_roads)) hidden_edges_.push_back(e);
  } catch (...) {
    close();  // no destructor runs for a constructor that throws
    throw;
  }
}

SumoFleetRun::~SumoFleetRun() {
  try {
    close();
  } catch (...) {
    // closing at the end of a failed run: nothing left to report
  }
}

void SumoFleetRun::close() {
  if (!open_) return;
  open_ = false;
  g_open = false;
  if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
}

double SumoFleetRun::advance() {
  if (!open_) throw std::runtime_error("SumoFleetRun: advance() after close()");
  const double c0 = cpuNow();
  libsumo::Simulation::step();
  const double c1 = cpuNow();
  t_s_ = libsumo::Simulation::getTime();
  for (const std::string& vid : libsumo::Simulation::getDepartedIDList()) {
    const std::string type = libsumo::Vehicle::getTypeID(vid);
    const bool ctl = type.rfind(config_.controlled_type_prefix, 0) == 0;
    if (!config_.ramp_type_id.empty() && type == config_.ramp_type_id)
      merging_.push_back({vid, libsumo::Vehicle::getRoadID(vid)});
    Vehicle v;
    v.controlled = ctl;
    v.depart_s = t_s_;
    if (ctl) {
      const std::vector<std::string> route = libsumo::Vehicle::getRoute(vid);
      v.destination = route.empty() ? std::string() : route.back();
      libsumo::Vehicle::setSpeedMode(vid, config_.speed_mode_barrier);
      ++controlled_now_;
    }
    v.id = fleet_.addVehicle(libsumo::Vehicle::getLength(vid), ctl, radarSeed(config_.run_seed, vid));
    names_.push_back(vid);
    traffic_of_id_.push_back(-1);
    vehicles_[vid] = std::move(v);
  }
  for (const std::string& vid : libsumo::Simulation::getArrivedIDList()) {
    ++counts_.arrived;
    if (!config_.arrival_marker.empty() && vid.find(config_.arrival_marker) != std::string::npos) ++counts_.arrived_end;
    const auto it = vehicles_.find(vid);
    if (it == vehicles_.end()) continue;
    counts_.travel_time_sum_s += t_s_ - it->second.depart_s;
    ++counts_.travel_time_n;
    if (it->second.controlled) {
      fleet_.removeControlled(it->second.id);
      sumo_checks_.erase(it->second.id);
      --controlled_now_;
    }
    vehicles_.erase(it);
  }
  switchMergedRampDrivers();
  applyHeadTimeGap();
  last_collisions_.clear();
  for (const libsumo::TraCICollision& c : libsumo::Simulation::getCollisions())
    last_collisions_.push_back({c.collider, c.victim, baseType(c.colliderType), baseType(c.victimType), c.type, c.lane,
                                c.colliderSpeed, c.victimSpeed, c.pos});
  counts_.collisions += last_collisions_.size();
  counts_.teleports += std::uint64_t(libsumo::Simulation::getStartingTeleportNumber());
  cost_.sumo_step_s += c1 - c0;
  cost_.bookkeeping_s += cpuNow() - c1;
  ++cost_.steps;
  return t_s_;
}

void SumoFleetRun::switchMergedRampDrivers() {
  std::size_t keep = 0;
  for (std::size_t i = 0; i < merging_.size(); ++i) {
    const Merging& m = merging_[i];
    if (!vehicles_.count(m.vid)) continue;  // arrived (or removed by a collision) on the ramp
    const std::string road = libsumo::Vehicle::getRoadID(m.vid);
    // still merging: on its ramp, on a junction, teleporting (""), or on the acceleration lane
    // (lane 0 of an acceleration edge, which ends without a connection)
    bool merged = !road.empty() && road != m.depart_edge && road[0] != ':';
    if (merged && config_.roads.acceleration_edges.count(road)) merged = libsumo::Vehicle::getLaneIndex(m.vid) > 0;
    if (merged) {
      for (const auto& [name, value] : config_.merged_lc_params)
        libsumo::Vehicle::setParameter(m.vid, "laneChangeModel." + name, toString(value));
    } else if (keep++ != i) {
      merging_[keep - 1] = std::move(merging_[i]);  // never onto itself: a self-move empties a string
    }
  }
  merging_.resize(keep);
}

void SumoFleetRun::applyHeadTimeGap() {
  if (config_.head_edges.empty()) return;
  const double k_real = std::floor(t_s_ / config_.head_interval_s);
  const std::size_t last = config_.head_tau_s.size() - 1;
  const std::optional<double> tau =
      config_.head_tau_s[k_real <= 0.0 ? 0 : std::min(last, static_cast<std::size_t>(k_real))];
  head_seen_.clear();
  if (tau) {
    for (const std::string& edge : config_.head_edges)
      for (const std::string& vid : libsumo::Edge::getLastStepVehicleIDs(edge)) {
        const auto v = vehicles_.find(vid);
        if (v == vehicles_.end() || v->second.controlled) continue;  // the controlled: their laws set v
        head_seen_.insert(vid);
        const auto [h, fresh] = at_head_.try_emplace(vid, HeadTau{0.0, *tau});
        if (fresh) h->second.own_s = libsumo::Vehicle::getTau(vid);
        if (fresh || h->second.set_s != *tau) libsumo::Vehicle::setTau(vid, *tau);  // a new interval's
        h->second.set_s = *tau;
      }
  }
  for (auto it = at_head_.begin(); it != at_head_.end();) {
    if (head_seen_.count(it->first)) {
      ++it;
    } else if (!vehicles_.count(it->first)) {
      it = at_head_.erase(it);  // arrived or removed by a collision
    } else {
      const std::string road = tau ? libsumo::Vehicle::getRoadID(it->first) : std::string();
      if (!road.empty() && road[0] == ':') {
        ++it;  // on a junction: between two head edges, or just past the last
      } else {
        libsumo::Vehicle::setTau(it->first, it->second.own_s);  // off the head, or an interval without a drop
        it = at_head_.erase(it);
      }
    }
  }
}

void SumoFleetRun::letNeighbourIn(const std::string& vid, ms::FleetControlledInput& in) {
  // SUMO's neighbour queries: mode 2 the left lane's leaders, 3 the right lane's; a left
  // neighbour signals into this lane with its right blinker, a right one with its left
  bool let_in = false;
  for (const int mode : {2, 3}) {
    const int toward_us = mode == 2 ? kBlinkerRight : kBlinkerLeft;
    for (const auto& [nid, gap_m] : libsumo::Vehicle::getNeighbors(vid, mode)) {
      if (gap_m < 0.0 || gap_m > config_.yield_range_m) continue;  // alongside, or too far
      if (in.leader_valid && in.leader_gap_m <= gap_m) continue;   // the own lead is nearer
      if ((libsumo::Vehicle::getSignals(nid) & toward_us) == 0) continue;
      in.leader_valid = true;
      in.leader_gap_m = gap_m;
      const auto l = vehicles_.find(nid);
      in.leader_index = l == vehicles_.end() ? -1 : traffic_of_id_[std::size_t(l->second.id)];
      in.leader_speed_mps = in.leader_index < 0 ? libsumo::Vehicle::getSpeed(nid) : std::nan("");
      let_in = true;
    }
  }
  if (let_in) ++counts_.yield_steps;
}

void SumoFleetRun::control(double stamp_s, const std::vector<double>& limits_mps, bool sample, bool keep_states) {
  if (!open_) throw std::runtime_error("SumoFleetRun: control() after close()");
  const double c0 = cpuNow();
  for (const auto& t : traffic_) traffic_of_id_[std::size_t(t.id)] = -1;
  traffic_.clear();
  roads_.clear();
  inputs_.clear();
  sample_x_.clear();
  sample_v_.clear();
  controlled_out_.clear();
  // Every vehicle's road is read on sample steps (the sample keeps the main line's), otherwise
  // only the controlled vehicles' (their speed mode depends on it). A vehicle the radar cannot
  // see is then one on a hidden edge (the ramps), from the edges' own vehicle lists: one getter
  // fewer per vehicle, a third of libsumo's lookups of a vehicle by its id.
  if (!sample) {
    ++hidden_step_;
    for (const std::string& e : hidden_edges_)
      for (const std::string& vid : libsumo::Edge::getLastStepVehicleIDs(e)) {
        const auto v = vehicles_.find(vid);
        if (v != vehicles_.end()) v->second.hidden_step = hidden_step_;
      }
  }
  // The departed vehicles, each on the road unless teleporting (its road then reads "" and its
  // position libsumo's invalid value: both getters test the same isVisible): the vehicles
  // Vehicle::getIDList would give, in its order.
  for (const auto& [vid, veh] : vehicles_) {
    const bool read_road = sample || veh.controlled;
    std::string road = read_road ? libsumo::Vehicle::getRoadID(vid) : std::string();
    if (read_road && road.empty()) continue;
    const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(vid);
    if (!read_road && p.x == libsumo::INVALID_DOUBLE_VALUE) continue;
    ms::FleetTrafficVehicle t;
    t.id = veh.id;
    t.x_m = p.x;
    t.y_m = p.y;
    t.speed_mps = libsumo::Vehicle::getSpeed(vid);
    t.accel_mps2 = std::nan("");  // read below where the fleet uses it: a controlled vehicle's follower
    roads_.push_back(std::move(road));  // "": not read this step
    const std::string& road_now = roads_.back();
    t.radar_visible = read_road ? startsWithOneOf(road_now, config_.visible_roads) : veh.hidden_step != hidden_step_;
    if (sample && startsWithOneOf(road_now, config_.sampled_roads)) {
      sample_x_.push_back(t.x_m);
      sample_v_.push_back(t.speed_mps);
    }
    traffic_of_id_[std::size_t(t.id)] = int(traffic_.size());
    if (veh.controlled) {
      ms::FleetControlledInput in;
      in.traffic_index = int(traffic_.size());
      inputs_.push_back(in);
    }
    traffic_.push_back(t);
  }
  const double c1 = cpuNow();
  // SUMO's leader (within the ACC's lead range) and follower (and its acceleration) of each
  // controlled vehicle
  for (ms::FleetControlledInput& in : inputs_) {
    const std::string& vid = names_[std::size_t(traffic_[std::size_t(in.traffic_index)].id)];
    const std::pair<std::string, double> lead = libsumo::Vehicle::getLeader(vid, config_.lead_range_m);
    if (!lead.first.empty()) {
      in.leader_valid = true;
      in.leader_gap_m = lead.second;
      const auto l = vehicles_.find(lead.first);
      in.leader_index = l == vehicles_.end() ? -1 : traffic_of_id_[std::size_t(l->second.id)];
      if (in.leader_index < 0) in.leader_speed_mps = libsumo::Vehicle::getSpeed(lead.first);
    }
    if (config_.yield_range_m > 0.0) letNeighbourIn(vid, in);
    const std::pair<std::string, double> fol = libsumo::Vehicle::getFollower(vid, config_.follower_range_m);
    if (!fol.first.empty()) {
      const auto f = vehicles_.find(fol.first);
      if (f != vehicles_.end()) in.follower_index = traffic_of_id_[std::size_t(f->second.id)];
      if (in.follower_index >= 0)
        traffic_[std::size_t(in.follower_index)].accel_mps2 = libsumo::Vehicle::getAcceleration(fol.first);
    }
  }
  const double c2 = cpuNow();
  const std::vector<ms::Fleet::Command>& commands = fleet_.step(stamp_s, traffic_, inputs_, limits_mps, keep_states);
  const double c3 = cpuNow();
  std::unordered_set<int> checks;
  for (const ms::Fleet::Command& c : commands) {
    const int ti = traffic_of_id_[std::size_t(c.id)];
    const std::string& vid = names_[std::size_t(c.id)];
    libsumo::Vehicle::setSpeed(vid, c.driver ? -1.0 : c.speed_mps);  // -1: SUMO's own driver model
    const ms::FleetTrafficVehicle& t = traffic_[std::size_t(ti)];
    if (c.driver || sumoChecksWanted(config_.roads, roads_[std::size_t(ti)], fleet_.laneOf(t.y_m),
                                     vehicles_.at(vid).destination))
      checks.insert(c.id);
    controlled_out_.push_back({c.id, t.x_m, t.speed_mps, &c});
  }
  for (const int id : checks)
    if (!sumo_checks_.count(id)) libsumo::Vehicle::setSpeedMode(names_[std::size_t(id)], config_.speed_mode_merge);
  for (const int id : sumo_checks_)
    if (!checks.count(id) && traffic_of_id_[std::size_t(id)] >= 0)
      libsumo::Vehicle::setSpeedMode(names_[std::size_t(id)], config_.speed_mode_barrier);
  sumo_checks_.swap(checks);
  const double c4 = cpuNow();
  if (inputs_.empty()) {
    cost_.metrics_fetch_s += c1 - c0;
  } else {
    cost_.fetch_s += c1 - c0;
    cost_.neighbours_s += c2 - c1;
    cost_.fleet_s += c3 - c2;
    cost_.command_s += c4 - c3;
    ++cost_.control_steps;
    cost_.fetched_vehicle_steps += traffic_.size();
    cost_.controlled_vehicle_steps += inputs_.size();
  }
}

}  // namespace middleway_sumo
