// Many controlled vehicles in a traffic simulator (middleway_sumo's SUMO runs), one call per
// 0.1 s step: each vehicle's radar view from this package's RadarModel (the RAV4 radar of the
// single-car simulator: range, field of view, 16 slots, noise, dropouts, lateral blend over a
// lane change), its lead (the simulator's leader, or the radar model's in-lane lead where that
// is a different, nearer vehicle) and posted limit, one MiddlewayPipeline cycle (the car's laws),
// the command as the next step's speed, and the run's per-step metrics of the controlled
// vehicles. ROS-free; the simulator's state comes in as plain vectors (middleway_sumo's
// SumoFleetRun fills them from libsumo's getters).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "middleway_controller/core/middleway_pipeline.h"
#include "middleway_sim/core/radar_model.h"

namespace middleway_sim {

struct FleetConfig {
  middleway_controller::MiddlewayPipelineConfig pipeline;
  RadarParams radar;                  // seed: replaced by each vehicle's own seed
  middleway_controller::DriveMode drive_mode = middleway_controller::DriveMode::kNormal;
  double set_speed_mps = 32.0;        // the driver's cruise set speed
  double step_s = 0.1;                // one pipeline cycle per step (10 Hz)
  double radar_period_s = 0.05;       // two radar cycles per step (20 Hz), same snapshot
  // The simulator's lanes: road lane (1 = leftmost) from the lateral coordinate y (positive to
  // the left): lane = 1 + round((leftmost_lane_y_m - y) / sim_lane_width_m).
  double sim_lane_width_m = 3.2;
  double leftmost_lane_y_m = -1.6;
  double min_gap_m = 2.5;             // SUMO's leader gap leaves out the follower's minGap
  double paper_rule_tol_mps = 0.5;    // |v - v_vsl| <= tol: "at" the limit
  double hard_brake_mps2 = -3.0;
  double headway_min_speed_mps = 1.0; // time headway only above this speed
  // The driver supervises the ACC (the deployment's safety concept): once the forward-collision
  // warning (the car's chime) has been on this long, the driver has taken over and brakes as
  // the traffic simulator's own driver model would, until the warning goes off. ASSUMED: a
  // brake reaction time to an alert on the order of 1 s.
  double driver_reaction_s = 1.0;
};

// One vehicle of the simulator in one step (front bumper position x along the road).
struct FleetTrafficVehicle {
  int id = -1;                        // Fleet::addVehicle's id
  double x_m = 0.0, y_m = 0.0, speed_mps = 0.0;
  // Read only for a controlled vehicle's follower (the hard-braking count); NaN is fine for the
  // others: the radar model's relative acceleration is not passed to the pipeline.
  double accel_mps2 = 0.0;
  bool radar_visible = true;          // on the main line (radar sees it); false on ramps
};

// A controlled vehicle's view from the simulator in one step.
struct FleetControlledInput {
  int traffic_index = -1;             // into the step's traffic vector
  int leader_index = -1;              // SUMO's leader within range (-1: none)
  double leader_gap_m = 0.0;          // SUMO's gap (without minGap)
  double leader_speed_mps = std::numeric_limits<double>::quiet_NaN();  // when leader_index is -1 but a leader exists
  bool leader_valid = false;
  int follower_index = -1;            // the vehicle directly behind (-1: none)
};

struct FleetMetrics {
  std::array<std::uint64_t, 5> mode_steps{};  // by middleway_controller::Mode
  std::uint64_t paper_below = 0, paper_at = 0, paper_above = 0;
  std::uint64_t ctrl_steps = 0, ctrl_compliant = 0;
  double min_gap_m = std::numeric_limits<double>::infinity();
  double min_headway_s = std::numeric_limits<double>::infinity();
  std::uint64_t fcw_events = 0;       // off-to-on edges of a vehicle's warning
  std::uint64_t hard_brakes_behind = 0;  // human follower steps below hard_brake_mps2
  std::uint64_t driver_takeovers = 0;    // off-to-on edges of a vehicle's takeover
  std::uint64_t driver_steps = 0;        // controlled vehicle-steps driven by the driver
  std::uint64_t radar_lead_steps = 0;    // steps whose lead was the radar's, not SUMO's leader
};

class Fleet {
 public:
  explicit Fleet(const FleetConfig& config);
  // Every vehicle of the run once (its length; controlled: a pipeline and a radar with this
  // seed). Returns its id.
  int addVehicle(double length_m, bool controlled, unsigned radar_seed);
  void removeControlled(int id);
  // The gantries' positions along the road (sorted), once; each step's posted limits follow.
  void setGantries(std::vector<double> gantry_x_m);

  struct Command {
    int id;
    double speed_mps;  // the next step's speed: max(0, v + u dt), u = 0 when no command
    std::optional<middleway_controller::PipelineState> state;
    bool driver = false;  // the driver has taken over (driver_reaction_s): speed_mps is the ACC's, unused
  };
  // One step at stamp_s: traffic = every vehicle in the simulator now, controlled = the
  // controlled ones among them; limits_mps[g] = gantry g's posted limit (NaN: none). The
  // commands are the fleet's own buffer, valid until the next step: a fresh vector of a few
  // hundred Commands each step was a large allocation, and glibc's malloc answers one by
  // consolidating its small free chunks, which cost 1.6 % of a whole-corridor run (perf).
  const std::vector<Command>& step(double stamp_s, const std::vector<FleetTrafficVehicle>& traffic,
                                   const std::vector<FleetControlledInput>& controlled,
                                   const std::vector<double>& limits_mps, bool keep_states = false);

  bool isControlled(int id) const;
  const FleetMetrics& metrics() const { return metrics_; }
  const FleetConfig& config() const { return config_; }
  int laneOf(double y_m) const;

 private:
  struct Known {
    double length_m = 4.8;
    int lane = 0;                 // 0: not seen yet
    int from_lane = 0;
    double lane_change_t_s = -1e9;
  };
  struct Controlled {
    middleway_controller::MiddlewayPipeline pipeline;
    RadarModel radar;
    bool fcw_on = false;
    double fcw_since_s = 0.0;  // when the warning came on (valid while fcw_on)
    bool driver = false;
  };
  FleetConfig config_;
  std::vector<Known> known_;
  std::vector<std::unique_ptr<Controlled>> controlled_;  // by id, null when not controlled
  std::vector<double> gantry_x_m_;
  double max_length_m_ = 0.0;  // of all vehicles added
  FleetMetrics metrics_;
  // scratch, reused
  struct ByX {
    double x_m;
    int index;  // in the step's traffic
  };
  std::vector<ByX> order_;       // the radar-visible vehicles by x
  std::vector<double> order_x_;  // their x, for the binary searches
  std::vector<Vehicle> view_;
  std::vector<middleway_controller::RadarTrackObservation> tracks_;
  std::vector<Command> out_;
};

}  // namespace middleway_sim
