// The whole virtual world of one drive, ROS-free: the ego RAV4 (dynamics + cruise), the
// scripted driver, traffic, radar, GPS along I-24 and the derived VSL schedule. The ROS node
// feeds it ACC_CONTROL frames and publishes what step() returns.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <gps2vsl/core/corridor.hpp>

#include "middleway_sim/core/can_emitter.h"
#include "middleway_sim/core/leader_profile.h"
#include "middleway_sim/core/longitudinal_dynamics.h"
#include "middleway_sim/core/radar_model.h"
#include "middleway_sim/core/traffic.h"
#include "middleway_sim/core/vsl_schedule.h"

namespace middleway_sim {

// The I-24 centreline (mile marker -> latitude/longitude, course) is gps2vsl's, read from its
// data/mm_locations.csv: mile markers grow eastward, so a westbound car's mile marker decreases.
using MileMarkerLine = gps2vsl::MileMarkerLine;

struct GeoPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
};

// The scripted driver: "T:engage", "T:brake" (disengages), "T:set=70" (set speed, mph),
// "T:mode=sport|normal|eco", comma separated, e.g. "3:mode=normal,3:set=75,5:engage".
struct DriverAction {
  enum Kind { kEngage, kBrake, kSetSpeed, kMode };
  double t_s = 0.0;
  Kind kind = kEngage;
  double set_speed_mph = 0.0;
  DriveMode mode = DriveMode::kNormal;
};
// Throws std::invalid_argument naming the bad item.
std::vector<DriverAction> parse_driver_script(const std::string& text);

// Scenario events, "name@START-END" (or "cut_in@T[:GAP_M]"), comma separated:
// gps_loss, radar_dropout, feed_outage (for the node: the VSL feed server's fault), cut_in,
// bus_errors (a corrupted SPEED frame besides the real ones every SPEED period, alternately
// with a wrong checksum and a wrong length: StepOutput::bus_error_frames).
struct ScenarioEvent {
  std::string name;
  double start_s = 0.0;
  double end_s = 0.0;
  double value = 0.0;  // cut_in: the gap (m) the vehicle cuts in at
};
std::vector<ScenarioEvent> parse_events(const std::string& text);

struct SimConfig {
  double start_mm = 69.9;           // westbound from here (mile markers decrease)
  double end_mm = 53.4;             // the drive ends here
  int ego_lane = 2;                 // 1 is the leftmost lane
  double initial_speed_mps = 25.0;
  double dt_s = 0.01;
  double field_t0_s = 0.0;          // field time at simulation time 0
  double gps_hz = 10.0;
  double gps_noise_m = 0.0;
  double command_timeout_s = 0.5;   // an older ACC_CONTROL is not followed (request 0)
  bool traffic = true;              // false: only the CSV leader (if any), no other vehicles
  DynamicsParams dynamics;
  TrafficParams traffic_params;
  RadarParams radar;
  std::vector<DriverAction> driver;
  std::vector<ScenarioEvent> events;
};

struct GpsFix {
  double t_s = 0.0;
  bool valid = false;               // false during GPS loss or off the mapped road
  GeoPoint position;
  double course_deg = 0.0;
  double speed_mps = 0.0;
};

struct Truth {
  double t_s = 0.0;
  double ego_position_m = 0.0, ego_mile_marker = 0.0, ego_speed_mps = 0.0, ego_accel_mps2 = 0.0;
  double accel_request_mps2 = 0.0;
  bool cruise_engaged = false;
  bool command_fresh = false;       // an ACC_CONTROL newer than command_timeout_s
  bool lead_present = false;
  int lead_id = -1;
  double gap_m = 0.0, lead_speed_mps = 0.0, time_headway_s = 0.0;
  bool collision = false;
  unsigned collisions = 0;
  double posted_limit_mph = 0.0;    // NaN when the ego is under no gantry's range
  int gantry_id = -1;
  double field_speed_mps = 0.0;
  std::string events;
};

struct StepOutput {
  std::vector<can_to_ros::Frame> frames;
  // bus_errors: frames no receiver can decode (nothing follows from them; kept apart so the
  // lockstep never waits for an answer to one).
  std::vector<can_to_ros::Frame> bus_error_frames;
  std::optional<GpsFix> gps;
  Truth truth;
};

class Simulation {
 public:
  // field may be empty when cfg.traffic is false; leader, line may be null (no GPS then).
  Simulation(const SimConfig& cfg, SpeedField field, const LeaderProfile* leader,
             const MileMarkerLine* line, std::vector<Gantry> gantries,
             std::vector<VslChange> schedule);

  // An ACC_CONTROL frame from the stack (other ids are ignored). Returns false when the frame
  // is ACC_CONTROL but undecodable (counted).
  bool on_can_frame(const can_to_ros::Frame& frame);
  StepOutput step();

  double t_s() const { return t_s_; }
  bool finished() const;
  bool event_active(const std::string& name) const;
  const Traffic& traffic() const { return traffic_; }
  const LongitudinalDynamics& ego() const { return ego_; }
  uint64_t bad_commands() const { return bad_commands_; }
  uint64_t commands() const { return commands_; }
  uint64_t bus_error_frames() const { return bus_error_frames_; }  // sent so far
  const CarCanState& can_state() const { return can_; }

 private:
  void apply_driver(double t);
  double manual_accel() const;

  SimConfig cfg_;
  SpeedField field_;
  const LeaderProfile* leader_;
  const MileMarkerLine* line_;
  std::vector<Gantry> gantries_;
  std::vector<VslChange> schedule_;
  Traffic traffic_;
  RadarModel radar_;
  LongitudinalDynamics ego_;
  CanEmitter emitter_;
  CarCanState can_;
  double t_s_ = 0.0;
  size_t next_driver_action_ = 0;
  double set_speed_mps_ = 0.0;
  double last_command_t_s_ = -1e9;
  double command_mps2_ = 0.0;
  uint64_t commands_ = 0, bad_commands_ = 0, bus_error_frames_ = 0;
  double next_gps_t_s_ = 0.0;
  double next_radar_t_s_ = 0.0;
  std::vector<bool> cut_in_done_;
  bool in_collision_ = false;
  unsigned collisions_ = 0;
  std::mt19937 rng_{11};
};

}  // namespace middleway_sim
