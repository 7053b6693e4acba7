// One SUMO run with its controlled vehicles, driven through libsumo's C++ API (the PyPI
// eclipse-sumo wheel's libsumocpp, the same SUMO build as the Python libsumo): per 0.1 s step
// one SUMO step, the departures and arrivals, every vehicle's position, speed and road read by
// libsumo's getters (no subscriptions: SUMO keeps none up to date inside its step, and no
// Python dict is built), SUMO's leader and follower of each controlled vehicle (and the
// follower's acceleration, for the hard-braking count), one
// middleway_sim::Fleet step (radar model + MiddlewayPipeline per vehicle) and the commands.
// The corridor study and the string scenario (Python, middleway_sumo.core) call it twice per
// step: advance(), then control() with that step's posted limits.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "middleway_sim/core/fleet.h"

namespace middleway_sumo {

// Where a lane ends on a controlled vehicle's route (an acceleration lane; the main edge before
// its own off-ramp) the merge or exit is the driver's, not the ACC's: SUMO's own checks are on
// there (README "Collisions: who and why").
struct RoadRules {
  std::unordered_set<std::string> acceleration_edges;  // edges whose lane beyond main_lanes is an acceleration lane
  std::unordered_map<std::string, std::string> exit_of;  // main edge -> the off-ramp it ends at
  int main_lanes = 4;
};

// True where SUMO's checks drive (model lane 1 = leftmost; destination: the route's last edge).
bool sumoChecksWanted(const RoadRules& rules, const std::string& road, int model_lane, const std::string& destination);

// A controlled vehicle's radar seed: CRC-32 of "<run seed>/<vehicle id>" (zlib's, as Python's
// zlib.crc32), so a run's noise depends on its seed and the vehicle, not on the order of departure.
unsigned radarSeed(int run_seed, const std::string& vehicle_id);

// The vType a vehicle was built from: SUMO gives a vehicle whose own parameters were changed
// (Vehicle::setTau) a type of its own, "<vType>@<vehicle id>".
std::string baseType(const std::string& type_id);

struct SumoFleetConfig {
  middleway_sim::FleetConfig fleet;       // its lane geometry is read from leftmost_lane
  std::vector<std::string> sumo_args;     // as for the sumo binary (first: the binary)
  std::string leftmost_lane;              // a main-line lane id: width and lateral position of lane 1
  std::string controlled_type_prefix = "middleway";  // vType ids of the controlled vehicles
  std::string visible_roads = "m:";       // first characters of the roads the radar sees
  std::string sampled_roads = "m";        // ... and of those sampled for the all-vehicle metrics
  RoadRules roads;
  std::string arrival_marker;             // an arrived vehicle whose id contains it left at the downstream end
  // A human driver from an on-ramp (vType ramp_type_id) gets merged_lc_params (lane-change
  // model parameter -> value, e.g. lcAssertive -> 1) once off its acceleration lane; its vType,
  // which says where it came from, stays. Empty ramp_type_id: no switch. (setType would not do:
  // SUMO's lane-change model keeps the parameters of the vType it was built with.)
  std::string ramp_type_id;
  std::map<std::string, double> merged_lc_params;
  // The capacity drop at the window's queue head: while interval k of head_interval_s (from
  // t = 0) lasts, a human driver on one of head_edges drives with the time gap head_tau_s[k]
  // (Vehicle::setTau, IDM's T) and gets its own back once off them (a junction between two of
  // them keeps it); an empty head_tau_s[k] is an interval without a drop, and the last value
  // holds past the last interval. Empty head_edges: none.
  std::vector<std::string> head_edges;
  std::vector<std::optional<double>> head_tau_s;
  double head_interval_s = 900.0;
  double lead_range_m = 250.0;            // SUMO's leader search (the ACC's lead range)
  // A design variant of the car's driver: it lets a neighbour in. The nearest vehicle ahead in
  // an adjacent lane whose blinker points into the car's lane, within this gap (m, SUMO's gap
  // without minGap), is the car's lead when nearer than its own. 0: never (the car's ACC
  // ignores blinkers, as the deployed car's does). SUMO's own drivers slow for such a neighbour
  // (LC2013's cooperation); a controlled car's speed is the fleet's command, which otherwise
  // leaves them no gap.
  double yield_range_m = 0.0;
  double follower_range_m = 60.0;         // "directly behind"
  int speed_mode_barrier = 0;             // all of SUMO's checks off: the barrier keeps the gap
  int speed_mode_merge = 31;              // all on
  int run_seed = 1;
};

// CPU time (this process) per part, and what was counted.
struct SumoFleetCost {
  double sumo_step_s = 0.0;     // libsumo's Simulation::step alone
  double bookkeeping_s = 0.0;   // departures, arrivals, collisions, teleports
  double fetch_s = 0.0;         // every vehicle's getters
  double neighbours_s = 0.0;    // SUMO's leader/follower of the controlled vehicles
  double fleet_s = 0.0;         // radar model, pipelines, the controlled vehicles' metrics
  double command_s = 0.0;       // setSpeed, speed modes
  double metrics_fetch_s = 0.0; // the getters on sample steps without controlled vehicles
  std::uint64_t steps = 0, control_steps = 0, fetched_vehicle_steps = 0, controlled_vehicle_steps = 0;
};

struct SumoFleetCounts {
  std::uint64_t collisions = 0, teleports = 0, arrived = 0, arrived_end = 0;
  double travel_time_sum_s = 0.0;  // departed and arrived within the run
  std::uint64_t travel_time_n = 0;
  std::uint64_t yield_steps = 0;   // controlled vehicle-steps whose lead was a neighbour let in
};

class SumoFleetRun {
 public:
  // Starts SUMO (one run per process: libsumo is a singleton) and reads the lane geometry.
  explicit SumoFleetRun(SumoFleetConfig config);
  ~SumoFleetRun();  // close()
  // Ends SUMO (idempotent); a closed run refuses advance() and control().
  void close();
  SumoFleetRun(const SumoFleetRun&) = delete;
  SumoFleetRun& operator=(const SumoFleetRun&) = delete;

  void setGantries(std::vector<double> gantry_x_m) { fleet_.setGantries(std::move(gantry_x_m)); }

  // One SUMO step and its departures (registered; controlled: speed mode barrier), arrivals,
  // collisions and teleports. Returns SUMO's time after it (s from --begin).
  double advance();

  // A controlled vehicle's command and, with keep_states, its state in the step.
  struct Controlled {
    int id;
    double x_m, speed_mps;  // now
    const middleway_sim::Fleet::Command* command;  // the fleet's, valid until the next control()
  };
  // The step's control: every vehicle's state, the controlled vehicles' neighbours, the fleet
  // step at stamp_s with limits_mps (per gantry, NaN: none), the commands (the driver's
  // takeover: SUMO's own driver model). With sample, sampleX/sampleV hold the vehicles on the
  // sampled roads afterwards.
  void control(double stamp_s, const std::vector<double>& limits_mps, bool sample, bool keep_states);

  bool anyControlled() const { return controlled_now_ > 0; }
  const std::vector<Controlled>& controlled() const { return controlled_out_; }
  const std::vector<double>& sampleX() const { return sample_x_; }
  const std::vector<double>& sampleV() const { return sample_v_; }
  const std::string& name(int id) const { return names_[std::size_t(id)]; }
  const middleway_sim::Fleet& fleet() const { return fleet_; }
  const SumoFleetCost& cost() const { return cost_; }
  const SumoFleetCounts& counts() const { return counts_; }
  // The last step's collisions (libsumo's records) for diagnostics.
  struct Collision {
    std::string collider, victim, collider_type, victim_type, type, lane;
    double collider_speed_mps, victim_speed_mps, pos_m;
  };
  const std::vector<Collision>& lastCollisions() const { return last_collisions_; }

 private:
  struct Vehicle {
    int id;
    bool controlled;
    std::string destination;  // the route's last edge (controlled only)
    double depart_s;
    std::uint64_t hidden_step = 0;  // the last control step that found it on a hidden edge
  };
  SumoFleetConfig config_;
  middleway_sim::Fleet fleet_;
  // In the network now. Ordered by id as SUMO's own vehicle dictionary is, so iterating it
  // visits the vehicles in Vehicle::getIDList's order without that list's string copies.
  std::map<std::string, Vehicle> vehicles_;
  std::vector<std::string> names_;                     // by fleet id
  int controlled_now_ = 0;
  bool open_ = true;
  double t_s_ = 0.0;
  // scratch of a step
  std::vector<middleway_sim::FleetTrafficVehicle> traffic_;
  std::vector<middleway_sim::FleetControlledInput> inputs_;
  std::vector<int> traffic_of_id_;  // fleet id -> index in traffic_, -1 when absent
  std::vector<std::string> roads_;  // by traffic index ("": not read this step)
  std::vector<std::string> hidden_edges_;  // the roads the radar does not see (not visible_roads)
  std::uint64_t hidden_step_ = 0;
  std::vector<Controlled> controlled_out_;
  std::vector<double> sample_x_, sample_v_;
  std::unordered_set<int> sumo_checks_;  // fleet ids in speed mode merge
  struct Merging {
    std::string vid, depart_edge;
  };
  std::vector<Merging> merging_;         // ramp drivers not yet off their acceleration lane
  void switchMergedRampDrivers();
  struct HeadTau {
    double own_s, set_s;  // the driver's own time gap, the one the head gave it
  };
  std::unordered_map<std::string, HeadTau> at_head_;  // human drivers at a head time gap
  std::unordered_set<std::string> head_seen_;        // scratch: those on a head edge this step
  void applyHeadTimeGap();
  // yield_range_m: a neighbour signalling into the lane as the controlled vehicle's lead
  void letNeighbourIn(const std::string& vid, middleway_sim::FleetControlledInput& in);
  std::vector<Collision> last_collisions_;
  SumoFleetCost cost_;
  SumoFleetCounts counts_;
};

}  // namespace middleway_sumo
