#include "middleway_sim/core/fleet.h"

#include "middleway_common/param_check.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace middleway_sim {

namespace mc = middleway_controller;

Fleet::Fleet(const FleetConfig& config) : config_(config) {
  const middleway::ParamCheck check = config.pipeline.validate();
  if (!check.ok()) throw std::invalid_argument("invalid pipeline config: " + check.message());
  middleway::ParamCheck own;
  own.range("sim_lane_width_m", config.sim_lane_width_m, 0.5, 10.0)
      .finite("leftmost_lane_y_m", config.leftmost_lane_y_m)
      .range("set_speed_mps", config.set_speed_mps, 0.0, 70.0)
      .range("step_s", config.step_s, 1e-3, 1.0)
      .range("radar_period_s", config.radar_period_s, 1e-3, std::isfinite(config.step_s) ? config.step_s : 1.0)
      .range("min_gap_m", config.min_gap_m, 0.0, 20.0)
      .range("paper_rule_tol_mps", config.paper_rule_tol_mps, 0.0, 5.0)
      .range("hard_brake_mps2", config.hard_brake_mps2, -20.0, 0.0)
      .range("headway_min_speed_mps", config.headway_min_speed_mps, 0.0, 10.0)
      .range("driver_reaction_s", config.driver_reaction_s, 0.0, 10.0)
      // the radar's ranges bound the fleet's view of each vehicle (step)
      .range("radar.max_range_m", config.radar.max_range_m, 1.0, 1000.0)
      .range("radar.lead_max_range_m", config.radar.lead_max_range_m, 1.0, 1000.0);
  if (!own.ok()) throw std::invalid_argument("fleet: " + own.message());
}

int Fleet::addVehicle(double length_m, bool controlled, unsigned radar_seed) {
  const int id = int(known_.size());
  Known k;
  k.length_m = length_m;
  max_length_m_ = std::max(max_length_m_, length_m);
  known_.push_back(k);
  if (controlled) {
    RadarParams rp = config_.radar;
    rp.seed = radar_seed;
    controlled_.resize(known_.size());
    controlled_[id].reset(new Controlled{mc::MiddlewayPipeline(config_.pipeline), RadarModel(rp)});
  }
  return id;
}

void Fleet::removeControlled(int id) {
  if (id >= 0 && id < int(controlled_.size())) controlled_[id].reset();
}

bool Fleet::isControlled(int id) const {
  return id >= 0 && id < int(controlled_.size()) && controlled_[id] != nullptr;
}

void Fleet::setGantries(std::vector<double> gantry_x_m) {
  std::sort(gantry_x_m.begin(), gantry_x_m.end());
  gantry_x_m_ = std::move(gantry_x_m);
}

int Fleet::laneOf(double y_m) const {
  return 1 + int(std::lround((config_.leftmost_lane_y_m - y_m) / config_.sim_lane_width_m));
}

const std::vector<Fleet::Command>& Fleet::step(double stamp_s, const std::vector<FleetTrafficVehicle>& traffic,
                                               const std::vector<FleetControlledInput>& controlled,
                                               const std::vector<double>& limits_mps, bool keep_states) {
  if (limits_mps.size() != gantry_x_m_.size())
    throw std::invalid_argument("fleet: " + std::to_string(limits_mps.size()) + " limits for " +
                                std::to_string(gantry_x_m_.size()) + " gantries");
  // Lanes (a change starts the radar model's lateral blend) and the radar-visible vehicles by x.
  order_.clear();
  for (int i = 0; i < int(traffic.size()); ++i) {
    const FleetTrafficVehicle& t = traffic[i];
    if (t.id < 0 || t.id >= int(known_.size())) throw std::out_of_range("fleet: unknown vehicle id");
    Known& k = known_[t.id];
    const int lane = laneOf(t.y_m);
    if (k.lane == 0) {
      k.lane = k.from_lane = lane;
    } else if (lane != k.lane) {
      // changed since the last step: the blend starts there, so both radar cycles of this
      // step (stamp - radar period, stamp) see it under way
      k.from_lane = k.lane;
      k.lane = lane;
      k.lane_change_t_s = stamp_s - config_.step_s;
    }
    if (t.radar_visible) order_.push_back({t.x_m, i});
  }
  // Sorted with their x beside them, so the comparisons read no vehicle records; std::sort
  // makes the same comparisons on the same sequence, so equal x keep their order.
  std::sort(order_.begin(), order_.end(), [](const ByX& a, const ByX& b) { return a.x_m < b.x_m; });
  order_x_.resize(order_.size());
  for (std::size_t j = 0; j < order_.size(); ++j) order_x_[j] = order_[j].x_m;
  // Candidates: front bumper within the radar's (or the ACC lead's) range plus the longest
  // vehicle (the model measures to the rear bumper and drops what is out of range).
  const double reach_m = std::max(config_.radar.max_range_m, config_.radar.lead_max_range_m) + max_length_m_;

  std::vector<Command>& out = out_;
  out.clear();
  for (const FleetControlledInput& c : controlled) {
    const FleetTrafficVehicle& ego = traffic.at(c.traffic_index);
    if (!isControlled(ego.id)) throw std::invalid_argument("fleet: vehicle is not controlled");
    Controlled& cv = *controlled_[ego.id];
    const Known& ek = known_[ego.id];
    // posted limit of the last gantry passed (none before the first)
    const auto g = std::upper_bound(gantry_x_m_.begin(), gantry_x_m_.end(), ego.x_m);
    const double limit = g == gantry_x_m_.begin() ? std::nan("") : limits_mps[g - gantry_x_m_.begin() - 1];
    const bool vsl_ok = std::isfinite(limit);
    // the radar's view: vehicles ahead (front bumper beyond ours) within reach
    view_.clear();
    const auto lo = std::upper_bound(order_x_.begin(), order_x_.end(), ego.x_m);
    const auto hi = std::upper_bound(lo, order_x_.end(), ego.x_m + reach_m);
    for (auto it = lo; it != hi; ++it) {
      const FleetTrafficVehicle& o = traffic[order_[it - order_x_.begin()].index];
      if (o.id == ego.id) continue;
      const Known& ok = known_[o.id];
      Vehicle v;
      v.id = o.id;
      v.lane = ok.lane;
      v.from_lane = ok.from_lane;
      v.lane_change_t_s = ok.lane_change_t_s;
      v.position_m = o.x_m;
      v.speed_mps = o.speed_mps;
      v.accel_mps2 = o.accel_mps2;
      v.length_m = ok.length_m;
      view_.push_back(v);
    }
    mc::MiddlewayPipeline& p = cv.pipeline;
    p.addCruise({stamp_s, true, config_.set_speed_mps});
    p.addVsl({stamp_s, vsl_ok, vsl_ok, vsl_ok ? limit : std::nan("")});
    // The ACC's lead: SUMO's leader, unless the radar has a different vehicle nearer in the
    // ego's lane. SUMO searches along the vehicle's route, so on an off-ramp's diverge it misses
    // the through vehicle physically ahead, which the car's radar sees (README "Collisions").
    const LeadSim radar_lead = cv.radar.lead(view_, ego.x_m, ego.speed_mps, ek.lane);
    bool lead_valid = c.leader_valid;
    double lead_gap_m = c.leader_gap_m + config_.min_gap_m;  // bumper to bumper
    double lead_speed_mps = !c.leader_valid          ? 0.0
                            : c.leader_index >= 0    ? traffic.at(c.leader_index).speed_mps
                                                     : c.leader_speed_mps;
    const int sumo_leader_id = c.leader_valid && c.leader_index >= 0 ? traffic.at(c.leader_index).id : -1;
    if (radar_lead.valid && radar_lead.vehicle_id != sumo_leader_id && (!lead_valid || radar_lead.distance_m < lead_gap_m)) {
      lead_valid = true;
      lead_gap_m = radar_lead.distance_m;
      lead_speed_mps = ego.speed_mps + radar_lead.rel_speed_mps;
      ++metrics_.radar_lead_steps;
    }
    if (lead_valid) {
      p.addLead({stamp_s, true, lead_gap_m, lead_speed_mps - ego.speed_mps});
    } else {
      p.addLead({stamp_s, false, 252.0, 0.0});
    }
    for (const double t : {stamp_s - config_.radar_period_s, stamp_s}) {
      const auto slots = cv.radar.scan(t, view_, ego.x_m, ego.speed_mps, ego.accel_mps2, ek.lane);
      tracks_.clear();
      for (int s = 0; s < RadarModel::kSlots; ++s) {
        const RadarTrackSim& tr = slots[s];
        if (tr.vehicle_id < 0) continue;  // empty slot: nothing sent (as the Python radar did)
        mc::RadarTrackObservation o;
        o.index = std::uint8_t(s);
        o.valid_flag = tr.valid;
        o.new_track = tr.new_track;
        o.long_dist_m = tr.long_dist_m;
        o.lat_dist_m = tr.lat_dist_m;
        o.rel_speed_mps = tr.rel_speed_mps;
        o.score = tr.score;
        tracks_.push_back(o);
      }
      p.addRadarCycle(t, tracks_);
    }
    std::optional<mc::PipelineState> st = p.addVehicleState(stamp_s, ego.speed_mps, config_.drive_mode);
    if (!st) throw std::runtime_error("fleet: non-finite ego speed of a controlled vehicle");
    const double u = st->command_published ? st->u_mps2 : 0.0;
    FleetMetrics& m = metrics_;
    if (st->fcw && !cv.fcw_on) {
      ++m.fcw_events;
      cv.fcw_since_s = stamp_s;
    }
    cv.fcw_on = st->fcw;
    // 1e-9: the reaction time counted in whole steps, not lost to the stamps' rounding
    const bool driver = cv.fcw_on && stamp_s - cv.fcw_since_s >= config_.driver_reaction_s - 1e-9;
    if (driver && !cv.driver) ++m.driver_takeovers;
    cv.driver = driver;
    if (driver) ++m.driver_steps;
    out.push_back({ego.id, std::max(0.0, ego.speed_mps + u * config_.step_s), std::nullopt, driver});

    // the controlled vehicles' metrics of this step
    ++m.ctrl_steps;
    ++m.mode_steps.at(std::size_t(st->mode));
    if (vsl_ok) {
      const double v = ego.speed_mps, tol = config_.paper_rule_tol_mps;
      if (v < limit - tol) {
        ++m.paper_below;
      } else if (v <= limit + tol) {
        ++m.paper_at;
      } else {
        ++m.paper_above;
      }
      if (v <= limit + tol) ++m.ctrl_compliant;
    }
    if (lead_valid) {
      m.min_gap_m = std::min(m.min_gap_m, lead_gap_m);
      if (ego.speed_mps > config_.headway_min_speed_mps)
        m.min_headway_s = std::min(m.min_headway_s, lead_gap_m / ego.speed_mps);
    }
    if (c.follower_index >= 0) {
      const FleetTrafficVehicle& f = traffic.at(c.follower_index);
      if (!isControlled(f.id) && f.accel_mps2 < config_.hard_brake_mps2) ++m.hard_brakes_behind;
    }
    if (keep_states) out.back().state = std::move(st);
  }
  return out;
}

}  // namespace middleway_sim
