// The RAV4's forward radar as its CAN shows it: 16 track slots (TRACK_A_i/TRACK_B_i),
// a vehicle keeps its slot while it stays in view, NEW_TRACK on its first cycle. Sees the
// vehicles ahead in the ego's and the adjacent lanes within range, with Gaussian noise and
// random per-track dropouts (seeded, so runs repeat). Also the ACC's own lead
// (DSU_CRUISE LEAD_DISTANCE, 252 m meaning none).
#pragma once

#include <array>
#include <random>
#include <utility>
#include <vector>

#include "middleway_sim/core/traffic.h"

namespace middleway_sim {

struct RadarParams {
  double max_range_m = 150.0;
  double min_range_m = 0.5;
  double max_lateral_m = 6.0;          // the ego's and the adjacent lanes
  double lane_width_m = 3.66;
  double long_noise_m = 0.15;          // standard deviations
  double lat_noise_m = 0.1;
  double speed_noise_mps = 0.1;
  double dropout_probability = 0.02;   // per track and cycle: the slot is sent invalid
  double lane_change_duration_s = 2.0; // lateral position blends over a lane change
  double lead_max_range_m = 250.0;     // DSU_CRUISE range; beyond it "no lead"
  unsigned seed = 7;
};

struct RadarTrackSim {
  bool valid = false;
  bool new_track = false;
  double long_dist_m = 0.0;
  double lat_dist_m = 0.0;   // positive to the left
  double rel_speed_mps = 0.0;
  double rel_accel_mps2 = 0.0;
  double score = 0.0;
  int vehicle_id = -1;       // ground truth, -1 for an empty slot
};

struct LeadSim {
  bool valid = false;        // false: LEAD_DISTANCE 252 (no lead)
  double distance_m = 252.0;
  double rel_speed_mps = 0.0;
  int vehicle_id = -1;
};

// Lateral offset of lane `lane` as seen from `ego_lane` (positive to the left; lane 1 is the
// leftmost lane, so a lower lane number is to the left).
double lateral_offset_m(double lane_width_m, int ego_lane, int lane);

class RadarModel {
 public:
  static constexpr int kSlots = 16;
  explicit RadarModel(const RadarParams& params = {});

  // One radar cycle at t_s for the ego at (position, speed, accel, lane).
  std::array<RadarTrackSim, kSlots> scan(double t_s, const std::vector<Vehicle>& vehicles,
                                        double ego_position_m, double ego_speed_mps,
                                        double ego_accel_mps2, int ego_lane);
  LeadSim lead(const std::vector<Vehicle>& vehicles, double ego_position_m, double ego_speed_mps,
               int ego_lane) const;
  const RadarParams& params() const { return params_; }

 private:
  struct Seen {
    const Vehicle* v;
    double dist, lat;
  };
  RadarParams params_;
  std::vector<std::pair<int, int>> slot_of_vehicle_;  // (vehicle id, slot), at most kSlots
  std::mt19937 rng_;
  std::vector<Seen> seen_;  // scratch of scan()
};

}  // namespace middleway_sim
