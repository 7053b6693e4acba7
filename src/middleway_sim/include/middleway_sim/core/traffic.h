// Traffic around the ego car on a westbound stretch of I-24. Every vehicle wants the speed of
// a speed field at its own (mile marker, time, lane) - the real RDS field, or a constant - and
// follows the vehicle ahead in its lane: it relaxes towards the lower of the field speed and
// the speed its gap allows at a time headway, and brakes at least as hard as kinematics
// require to stop short of the vehicle ahead (so traffic with room runs at the field speed,
// and nobody runs into anybody). A scripted vehicle (a leader from CSV) takes its speed from its profile.
// Vehicles live in a window around the ego car; the window is refilled at its edges.
//
// Road coordinate: position_m along the westbound direction of travel (front bumper);
// mile marker = origin_mm - position_m / 1609.344.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "middleway_sim/core/leader_profile.h"

namespace middleway_sim {

struct Vehicle {
  int id = 0;
  int lane = 2;              // 1..4
  double position_m = 0.0;   // front bumper
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  double length_m = 4.8;
  bool scripted = false;     // speed from a LeaderProfile
  double lane_change_t_s = -1e9;  // time of its last lane change (radar lateral smoothing)
  int from_lane = 2;
};

struct CarFollowingParams {
  double accel_max_mps2 = 1.5;
  double decel_comfort_mps2 = 2.5;   // for speed changes of the field
  double decel_max_mps2 = 8.0;       // physical limit, for safety braking
  double time_headway_s = 1.2;
  double min_gap_m = 2.5;            // standstill gap
  double relax_s = 1.5;              // time constant towards the target speed
};

// Acceleration of a following vehicle; gap_m infinite means a free road.
double follow_accel_mps2(const CarFollowingParams& p, double speed_mps, double desired_mps,
                         double gap_m, double lead_speed_mps);

struct TrafficParams {
  CarFollowingParams follow;
  double window_behind_m = 150.0;
  double window_ahead_m = 260.0;
  double spawn_headway_s = 2.0;     // spacing of new vehicles: min_gap + speed * headway
  double spawn_jitter = 0.3;        // +- fraction of the spacing (random, seeded)
  double initial_leader_gap_m = 40.0;   // the ego lane's first vehicle at the start
  double scripted_leader_gap_m = 40.0;  // a CSV leader's gap to the ego at the start
  double min_desired_mps = 0.5;     // a field speed of ~0 still lets queues creep
  // Gap filling: drivers in the adjacent lanes move into a large gap ahead of the ego (as on
  // the real road, where a car that holds back does not keep an empty lane ahead of it).
  // Checked once a second: a gap over max(fill_min_gap_m, fill_time_gap_s x ego speed) is
  // filled, with probability fill_probability, by an adjacent vehicle that lands at least
  // fill_land_headway_s x ego speed + min gap ahead of the ego and 15 m behind the leader.
  bool gap_filling = true;
  double fill_min_gap_m = 60.0;
  double fill_time_gap_s = 3.0;
  double fill_land_headway_s = 1.2;
  double fill_probability = 0.3;
  unsigned seed = 1;
};

// The desired speed of a vehicle: (mile marker, t_s, lane) -> m/s.
using SpeedField = std::function<double(double mm, double t_s, int lane)>;

class Traffic {
 public:
  // lanes: the lanes to simulate (e.g. {1,2,3} around an ego in lane 2).
  Traffic(const TrafficParams& params, SpeedField field, double origin_mm, std::vector<int> lanes);

  // Fills the window around the ego (ego lane only ahead of it); with a leader profile the
  // first vehicle ahead in the profile's lane (or the ego's) is the scripted leader, its
  // profile's time 0 at t_s.
  void initialize(double t_s, double ego_position_m, double ego_speed_mps, int ego_lane,
                  const LeaderProfile* leader);
  // Advances by dt with the ego at its new state (vehicles behind the ego follow it).
  void step(double t_s, double dt_s, double ego_position_m, double ego_speed_mps, int ego_lane);

  const std::vector<Vehicle>& vehicles() const { return vehicles_; }
  // The nearest vehicle ahead of the ego in its lane (nullptr when none).
  const Vehicle* leader_of(double ego_position_m, int lane) const;
  // Moves the adjacent-lane vehicle ahead of the ego nearest to gap_m (within [5, 2 gap_m])
  // into the ego's lane; returns its id or -1 when there is none.
  int cut_in(double t_s, double ego_position_m, int ego_lane, double gap_m);
  double mile_marker(double position_m) const;
  int spawned() const { return next_id_; }
  int gap_fills() const { return gap_fills_; }

 private:
  double spacing_m(double speed_mps);
  double desired_mps(const Vehicle& v, double t_s) const;
  double closing_margin_mps(double gap_m) const;
  void refill(double t_s, double ego_position_m, double ego_speed_mps, int ego_lane);

  TrafficParams params_;
  SpeedField field_;
  double origin_mm_;
  std::vector<int> lanes_;
  std::vector<Vehicle> vehicles_;
  const LeaderProfile* leader_ = nullptr;
  int leader_id_ = -1;
  double leader_t0_s_ = 0.0;
  int next_id_ = 0;
  int gap_fills_ = 0;
  double next_fill_check_t_s_ = -1e9;
  std::mt19937 rng_;
  void fill_gap(double t_s, double ego_position_m, double ego_speed_mps, int ego_lane);
};

}  // namespace middleway_sim
