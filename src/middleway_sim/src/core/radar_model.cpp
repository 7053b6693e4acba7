#include "middleway_sim/core/radar_model.h"

#include <algorithm>
#include <cmath>

namespace middleway_sim {

double lateral_offset_m(double lane_width_m, int ego_lane, int lane) {
  return (ego_lane - lane) * lane_width_m;
}

RadarModel::RadarModel(const RadarParams& params) : params_(params), rng_(params.seed) {}

std::array<RadarTrackSim, RadarModel::kSlots> RadarModel::scan(
    double t_s, const std::vector<Vehicle>& vehicles, double ego_pos, double ego_speed,
    double ego_accel, int ego_lane) {
  // Scratch reused across cycles (a fleet runs two scans per vehicle and step): no allocation
  // once the vectors have grown.
  std::vector<Seen>& seen = seen_;
  seen.clear();
  for (const auto& v : vehicles) {
    const double dist = v.position_m - v.length_m - ego_pos;
    // Lateral position blends from the old to the new lane over a lane change.
    double lat = lateral_offset_m(params_.lane_width_m, ego_lane, v.lane);
    const double since = t_s - v.lane_change_t_s;
    if (since >= 0.0 && since < params_.lane_change_duration_s) {
      const double f = since / params_.lane_change_duration_s;
      lat = (1 - f) * lateral_offset_m(params_.lane_width_m, ego_lane, v.from_lane) + f * lat;
    }
    if (dist < params_.min_range_m || dist > params_.max_range_m) continue;
    if (std::abs(lat) > params_.max_lateral_m) continue;
    seen.push_back({&v, dist, lat});
  }
  std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) { return a.dist < b.dist; });
  if (seen.size() > size_t(kSlots)) seen.resize(kSlots);

  // Keep the slots of vehicles still in view; free the others (at most kSlots of each).
  const auto in_view = [&](int id) {
    return std::any_of(seen.begin(), seen.end(), [id](const Seen& s) { return s.v->id == id; });
  };
  slot_of_vehicle_.erase(std::remove_if(slot_of_vehicle_.begin(), slot_of_vehicle_.end(),
                                        [&](const std::pair<int, int>& kv) { return !in_view(kv.first); }),
                         slot_of_vehicle_.end());
  std::array<bool, kSlots> used{};
  for (const auto& kv : slot_of_vehicle_) used[kv.second] = true;

  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::array<RadarTrackSim, kSlots> out{};
  for (const auto& s : seen) {
    bool is_new = false;
    const int id = s.v->id;
    auto it = std::find_if(slot_of_vehicle_.begin(), slot_of_vehicle_.end(),
                           [id](const std::pair<int, int>& kv) { return kv.first == id; });
    int slot;
    if (it == slot_of_vehicle_.end()) {
      slot = int(std::find(used.begin(), used.end(), false) - used.begin());
      used[slot] = true;
      slot_of_vehicle_.emplace_back(id, slot);
      is_new = true;
    } else {
      slot = it->second;
    }
    RadarTrackSim& tr = out[slot];
    tr.vehicle_id = s.v->id;
    tr.new_track = is_new;
    tr.valid = !(u01(rng_) < params_.dropout_probability);
    tr.long_dist_m = std::max(0.0, s.dist + params_.long_noise_m * n01(rng_));
    tr.lat_dist_m = s.lat + params_.lat_noise_m * n01(rng_);
    tr.rel_speed_mps = s.v->speed_mps - ego_speed + params_.speed_noise_mps * n01(rng_);
    tr.rel_accel_mps2 = s.v->accel_mps2 - ego_accel;
    tr.score = 100.0;
  }
  return out;
}

LeadSim RadarModel::lead(const std::vector<Vehicle>& vehicles, double ego_pos, double ego_speed,
                         int ego_lane) const {
  LeadSim best;
  for (const auto& v : vehicles) {
    if (v.lane != ego_lane) continue;
    const double dist = v.position_m - v.length_m - ego_pos;
    if (dist < 0.0 || dist > params_.lead_max_range_m) continue;
    if (!best.valid || dist < best.distance_m) {
      best.valid = true;
      best.distance_m = dist;
      best.rel_speed_mps = v.speed_mps - ego_speed;
      best.vehicle_id = v.id;
    }
  }
  return best;
}

}  // namespace middleway_sim
