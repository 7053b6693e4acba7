#include "middleway_sim/core/traffic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "middleway_sim/core/units.h"

namespace middleway_sim {

double follow_accel_mps2(const CarFollowingParams& p, double v, double v_desired, double gap_m,
                         double v_lead) {
  // Towards the field speed, gently.
  double a = std::clamp((std::max(0.0, v_desired) - v) / p.relax_s, -p.decel_comfort_mps2,
                        p.accel_max_mps2);
  if (std::isfinite(gap_m)) {
    // Towards the speed the gap allows at the time headway, as hard as needed.
    const double v_gap = std::max(0.0, (gap_m - p.min_gap_m) / p.time_headway_s);
    a = std::min(a, (v_gap - v) / p.relax_s);
    // Safe speed: able to stop behind the lead at the comfortable rate even if it brakes as
    // hard (v^2 <= v_lead^2 + 2 b room); tracked quickly, with up to the physical limit.
    const double room = std::max(0.0, gap_m - p.min_gap_m);
    const double v_safe = std::sqrt(v_lead * v_lead + 2.0 * p.decel_comfort_mps2 * room);
    a = std::min(a, (v_safe - v) / 0.5);
    if (v > v_lead) {
      // Kinematic braking to reach the lead's speed before the standstill gap is used up.
      a = std::min(a, room > 0.1 ? -(v - v_lead) * (v - v_lead) / (2.0 * room) : -p.decel_max_mps2);
    }
  }
  return std::clamp(a, -p.decel_max_mps2, p.accel_max_mps2);
}

Traffic::Traffic(const TrafficParams& params, SpeedField field, double origin_mm,
                 std::vector<int> lanes)
    : params_(params), field_(std::move(field)), origin_mm_(origin_mm), lanes_(std::move(lanes)),
      rng_(params.seed) {
  if (!field_) throw std::invalid_argument("Traffic: no speed field");
  for (int l : lanes_) if (l < 1 || l > 4) throw std::invalid_argument("Traffic: lane 1..4");
}

double Traffic::mile_marker(double position_m) const {
  return origin_mm_ - position_m / kMetersPerMile;
}

double Traffic::spacing_m(double speed_mps) {
  std::uniform_real_distribution<double> jitter(1.0 - params_.spawn_jitter, 1.0 + params_.spawn_jitter);
  return 4.8 + (params_.follow.min_gap_m + speed_mps * params_.spawn_headway_s) * jitter(rng_);
}

double Traffic::closing_margin_mps(double gap_m) const {
  // The speed difference a follower can shed at the comfortable deceleration within gap_m.
  const double room = std::max(0.0, gap_m - params_.follow.min_gap_m);
  return std::sqrt(2.0 * params_.follow.decel_comfort_mps2 * room);
}

double Traffic::desired_mps(const Vehicle& v, double t_s) const {
  return std::max(params_.min_desired_mps, field_(mile_marker(v.position_m), t_s, v.lane));
}

void Traffic::initialize(double t_s, double ego_pos, double ego_speed, int ego_lane,
                         const LeaderProfile* leader) {
  vehicles_.clear();
  leader_ = leader;
  leader_id_ = -1;
  leader_t0_s_ = t_s;  // the profile's time 0 is the start of the drive
  if (leader_) {
    Vehicle v;
    v.id = next_id_++;
    v.lane = leader_->lane(0.0) > 0 ? leader_->lane(0.0) : ego_lane;
    v.from_lane = v.lane;
    v.position_m = ego_pos + params_.scripted_leader_gap_m + v.length_m;
    v.speed_mps = leader_->speed_mps(0.0);
    v.scripted = true;
    leader_id_ = v.id;
    vehicles_.push_back(v);
  }
  // The ego-lane leader starts at the initial gap, at the field speed there.
  refill(t_s, ego_pos, ego_speed, ego_lane);
}

const Vehicle* Traffic::leader_of(double ego_pos, int lane) const {
  const Vehicle* best = nullptr;
  for (const auto& v : vehicles_) {
    if (v.lane != lane || v.position_m - v.length_m < ego_pos - 0.5) continue;
    if (!best || v.position_m < best->position_m) best = &v;
  }
  return best;
}

void Traffic::refill(double t_s, double ego_pos, double ego_speed, int ego_lane) {
  const double front = ego_pos + params_.window_ahead_m, rear = ego_pos - params_.window_behind_m;
  for (int lane : lanes_) {
    std::vector<Vehicle*> in_lane;
    for (auto& v : vehicles_) if (v.lane == lane) in_lane.push_back(&v);
    std::sort(in_lane.begin(), in_lane.end(),
              [](const Vehicle* a, const Vehicle* b) { return a->position_m < b->position_m; });
    // The lane's lower bound: behind the ego only in the other lanes.
    const bool ego_lane_here = (lane == ego_lane);
    double lowest = ego_lane_here ? ego_pos : rear;
    double highest;
    if (in_lane.empty()) {
      // Seed the lane: the ego lane at the leader gap, the others from the rear edge.
      Vehicle v;
      v.lane = v.from_lane = lane;
      v.position_m = ego_lane_here ? ego_pos + params_.initial_leader_gap_m + v.length_m
                                   : rear + v.length_m;
      v.speed_mps = desired_mps(v, t_s);
      if (ego_lane_here) {
        // Not so slow that the ego could not stop behind it gently.
        v.speed_mps = std::max(v.speed_mps, ego_speed - closing_margin_mps(params_.initial_leader_gap_m));
      }
      v.id = next_id_++;
      vehicles_.push_back(v);
      highest = v.position_m;
    } else {
      highest = in_lane.back()->position_m;
      // Rear refill (adjacent lanes): faster traffic keeps arriving from behind.
      double lowest_now = in_lane.front()->position_m - in_lane.front()->length_m;
      if (!ego_lane_here) {
        while (lowest_now - rear > 0) {
          Vehicle v;
          v.lane = v.from_lane = lane;
          const Vehicle* ahead = in_lane.front();
          v.speed_mps = desired_mps(Vehicle{0, lane, lowest_now}, t_s);
          const double sp = spacing_m(v.speed_mps);
          // Not so fast that it could not brake gently to the vehicle ahead of it.
          v.speed_mps = std::min(v.speed_mps, ahead->speed_mps + closing_margin_mps(sp - v.length_m));
          if (lowest_now - sp < rear) break;
          v.position_m = lowest_now - sp + v.length_m;
          v.id = next_id_++;
          vehicles_.push_back(v);
          lowest_now = v.position_m - v.length_m;
          in_lane.clear();
          for (auto& o : vehicles_) if (o.lane == lane) in_lane.push_back(&o);
          std::sort(in_lane.begin(), in_lane.end(),
                    [](const Vehicle* a, const Vehicle* b) { return a->position_m < b->position_m; });
        }
      }
      (void)lowest;
    }
    // Front refill: new vehicles at the front edge, at the field speed there.
    double highest_speed = 0.0;
    for (const auto& o : vehicles_) if (o.lane == lane && o.position_m == highest) highest_speed = o.speed_mps;
    while (true) {
      Vehicle probe;
      probe.lane = lane;
      probe.position_m = highest;
      const double v_field = desired_mps(probe, t_s);
      const double sp = spacing_m(v_field);
      if (highest + sp > front) break;
      Vehicle v;
      v.lane = v.from_lane = lane;
      v.position_m = highest + sp;
      // Not so slow that the vehicle behind could not brake gently to it.
      v.speed_mps = std::max(desired_mps(v, t_s), highest_speed - closing_margin_mps(sp - v.length_m));
      highest_speed = v.speed_mps;
      v.id = next_id_++;
      vehicles_.push_back(v);
      highest = v.position_m;
    }
  }
}

void Traffic::step(double t_s, double dt_s, double ego_pos, double ego_speed, int ego_lane) {
  if (!(dt_s > 0.0)) return;
  // Scripted leader lane changes (a lane column in the CSV makes cut-ins and cut-outs).
  for (auto& v : vehicles_) {
    if (v.scripted && leader_ && leader_->has_lane()) {
      const int l = leader_->lane(t_s - leader_t0_s_);
      if (l != v.lane) { v.from_lane = v.lane; v.lane = l; v.lane_change_t_s = t_s; }
    }
  }
  // Accelerations from the state at the start of the step.
  std::vector<double> accel(vehicles_.size(), 0.0);
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    const Vehicle& v = vehicles_[i];
    if (v.scripted) continue;
    double gap = std::numeric_limits<double>::infinity(), lead_v = 0.0;
    for (const auto& o : vehicles_) {
      if (&o == &v || o.lane != v.lane || o.position_m <= v.position_m) continue;
      const double g = o.position_m - o.length_m - v.position_m;
      if (g < gap) { gap = g; lead_v = o.speed_mps; }
    }
    if (v.lane == ego_lane && ego_pos > v.position_m) {  // the ego car is ahead of it
      const double g = ego_pos - 4.6 - v.position_m;
      if (g < gap) { gap = g; lead_v = ego_speed; }
    }
    accel[i] = follow_accel_mps2(params_.follow, v.speed_mps, desired_mps(v, t_s), gap, lead_v);
  }
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    double v_next;
    if (v.scripted) {
      v_next = leader_->speed_mps(t_s + dt_s - leader_t0_s_);
      v.accel_mps2 = (v_next - v.speed_mps) / dt_s;
    } else {
      v_next = std::max(0.0, v.speed_mps + accel[i] * dt_s);
      v.accel_mps2 = (v_next - v.speed_mps) / dt_s;
    }
    v.position_m += 0.5 * (v.speed_mps + v_next) * dt_s;
    v.speed_mps = v_next;
  }
  // Drop vehicles that left the window (never the scripted leader while it is ahead).
  const double front = ego_pos + params_.window_ahead_m + 50.0, rear = ego_pos - params_.window_behind_m - 20.0;
  vehicles_.erase(std::remove_if(vehicles_.begin(), vehicles_.end(), [&](const Vehicle& v) {
                    if (v.scripted) return v.position_m < rear;
                    if (v.position_m > front || v.position_m < rear) return true;
                    // Ego-lane vehicles that the ego has passed would be behind it in its lane.
                    return v.lane == ego_lane && v.position_m < ego_pos - 1.0;
                  }), vehicles_.end());
  refill(t_s + dt_s, ego_pos, ego_speed, ego_lane);
  if (params_.gap_filling && t_s >= next_fill_check_t_s_) {
    next_fill_check_t_s_ = t_s + 1.0;
    fill_gap(t_s, ego_pos, ego_speed, ego_lane);
  }
}

void Traffic::fill_gap(double t_s, double ego_pos, double ego_speed, int ego_lane) {
  const Vehicle* lead = leader_of(ego_pos, ego_lane);
  if (lead && lead->scripted) return;  // a scripted leader's scenario is not disturbed
  const double gap = lead ? lead->position_m - lead->length_m - ego_pos : params_.window_ahead_m;
  if (gap < std::max(params_.fill_min_gap_m, params_.fill_time_gap_s * ego_speed)) return;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  if (u01(rng_) >= params_.fill_probability) return;
  const double land_min = params_.follow.min_gap_m + params_.fill_land_headway_s * ego_speed;
  Vehicle* best = nullptr;
  for (auto& v : vehicles_) {
    if (v.scripted || std::abs(v.lane - ego_lane) != 1) continue;
    const double g = v.position_m - v.length_m - ego_pos;
    if (g < land_min || v.position_m > ego_pos + gap - 15.0) continue;
    if (v.speed_mps + closing_margin_mps(g) < ego_speed) continue;  // the ego could not brake gently to it
    if (!best || v.position_m < best->position_m) best = &v;
  }
  if (!best) return;
  best->from_lane = best->lane;
  best->lane = ego_lane;
  best->lane_change_t_s = t_s;
  ++gap_fills_;
}

int Traffic::cut_in(double t_s, double ego_pos, int ego_lane, double gap_m) {
  Vehicle* best = nullptr;
  for (auto& v : vehicles_) {
    if (v.lane == ego_lane || std::abs(v.lane - ego_lane) != 1 || v.scripted) continue;
    const double g = v.position_m - v.length_m - ego_pos;
    if (g < 5.0 || g > 2.0 * gap_m) continue;
    if (!best || std::abs(g - gap_m) < std::abs(best->position_m - best->length_m - ego_pos - gap_m)) best = &v;
  }
  if (!best) return -1;
  best->from_lane = best->lane;
  best->lane = ego_lane;
  best->lane_change_t_s = t_s;
  return best->id;
}

}  // namespace middleway_sim
