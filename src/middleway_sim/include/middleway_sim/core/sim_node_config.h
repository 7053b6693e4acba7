// The simulator node's configuration and the data of one drive, ROS-free. The defaults live
// here only (the ROS layer reads overrides); validate() names every bad value with its range.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <can_to_ros/core/accel_command.h>
#include <gps2vsl/core/node_config.hpp>
#include <middleway_common/param_check.h>

#include "middleway_sim/core/leader_profile.h"
#include "middleway_sim/core/rds_speed_field.h"
#include "middleway_sim/core/simulation.h"
#include "middleway_sim/core/vsl_schedule.h"

namespace middleway_sim {

struct SimNodeConfig {
  // Data (empty: none). Traffic needs rds.
  std::string rds, leader, mm_locations, gantries, schedule;
  std::string driver = "1:mode=normal,1:set=75,5:engage";
  std::string events;
  std::string summary;               // JSON written at the end of the drive
  std::string feed_control_url;      // the gps2vsl feed server's /control (feed_outage events)
  double duration_s = 0.0;           // simulated seconds; 0: until end_mm
  double time_factor = 0.0;          // at most this many simulated seconds per wall second; 0: unlimited
  double truth_rate_hz = 20.0;       // /sim/truth
  double progress_period_s = 30.0;   // a progress line every this many simulated seconds
  double wait_for_stack_s = 60.0;    // wall seconds for the stack to come up
  double step_timeout_s = 10.0;      // wall seconds a step waits for the stack before it gives up
  // The ticks lockstep waits for: the nodes' own parameters when set, else their own defaults
  // (the owning packages' core structs, not a copy).
  double sender_rate_hz = can_to_ros::AccelSenderConfig{}.rate_hz;  // ACC_CONTROL sender
  double vsl_rate_hz = gps2vsl::NodeConfig{}.publish_rate_hz;       // gps2vsl's /vsl/state
  bool wait_for_controller = true;   // false: drive without middleway_controller (no state to wait for)
  bool shutdown_at_end = true;       // end the process (and the launch) when the drive ends
  int seed = 1;
  SimConfig sim;                     // start_mm, end_mm, initial_speed_mps, ... (simulation.h)
};

// Every violation, one line each: "parameter 'time_factor' = nan: must be a finite number in [0, 1000]".
middleway::ParamCheck validate(const SimNodeConfig& c);

// Everything a drive reads from files, loaded and checked before anything starts.
struct SimWorld {
  std::unique_ptr<RdsSpeedField> field;
  std::unique_ptr<LeaderProfile> leader;
  std::unique_ptr<MileMarkerLine> line;
  std::vector<Gantry> gantries;
  std::vector<VslChange> schedule;   // t_s on the drive's field time
  double clock0_s = 0.0;             // ROS time at simulation time 0
  std::unique_ptr<Simulation> sim;
};

// Parses the driver script and events, loads the files, builds the Simulation (seeded from
// c.seed). Throws std::runtime_error / std::invalid_argument naming the file or item.
SimWorld load_world(const SimNodeConfig& c);

}  // namespace middleway_sim
