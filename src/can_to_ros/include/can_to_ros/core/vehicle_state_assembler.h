// Turns decoded CAN frames into the plain vehicle, cruise, lead and radar-cycle structs the ROS
// layer publishes. ROS-free; time is the frames' stamps. Only frames that pass the length and
// checksum checks change any value. Units are converted here (km/h -> m/s).
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include <middleway_common/units.h>

#include "can_to_ros/core/drive_mode.h"
#include "can_to_ros/core/frame.h"
#include "can_to_ros/dbc/codec.h"

namespace can_to_ros {

constexpr double kNoLeadDistance_m = 252.0;  // DSU_CRUISE.LEAD_DISTANCE when there is no lead
constexpr int kRadarTracks = 16;


struct VehicleStateData {
  double stamp_s = 0.0;
  double speed_mps = 0.0;
  double wheel_speed_fl_mps = 0.0, wheel_speed_fr_mps = 0.0;
  double wheel_speed_rl_mps = 0.0, wheel_speed_rr_mps = 0.0;
  DriveMode drive_mode = DriveMode::kNormal;
  bool brake_pressed = false;
  bool gas_released = true;
};

struct CruiseStateData {
  double stamp_s = 0.0;
  bool main_on = false;
  bool engaged = false;         // PCM_CRUISE.CRUISE_ACTIVE
  uint8_t cruise_state = 0;     // PCM_CRUISE.CRUISE_STATE
  bool controls_allowed = false;
  double set_speed_mps = 0.0;   // PCM_CRUISE_2.SET_SPEED
};

struct LeadVehicleData {
  double stamp_s = 0.0;
  bool valid = false;
  double distance_m = kNoLeadDistance_m;
  double rel_speed_mps = 0.0;
};

struct RadarTrackData {
  uint8_t index = 0;
  bool valid = false;      // TRACK_A.VALID (false when TRACK_A was not received this cycle)
  bool new_track = false;
  double long_dist_m = std::numeric_limits<double>::quiet_NaN();
  double lat_dist_m = std::numeric_limits<double>::quiet_NaN();
  double rel_speed_mps = std::numeric_limits<double>::quiet_NaN();
  double rel_accel_mps2 = std::numeric_limits<double>::quiet_NaN();
  double score = std::numeric_limits<double>::quiet_NaN();
};

struct RadarCycleData {
  double stamp_s = 0.0;  // stamp of the cycle's last TRACK_A frame
  std::array<RadarTrackData, kRadarTracks> tracks{};
  int received_a = 0, received_b = 0;  // TRACK_A / TRACK_B frames that made it into the cycle
};

struct RxCounters {
  uint64_t frames = 0;        // frames fed
  uint64_t decoded = 0;       // frames decoded into values
  uint64_t bad_length = 0;
  uint64_t bad_checksum = 0;
  uint64_t unknown_id = 0;    // ids not in the DBC
  uint64_t other_bus = 0;     // known ids seen on a bus they are not read from (ignored)
  uint64_t error_frames = 0;
  uint64_t radar_cycles = 0;
};

class VehicleStateAssembler {
 public:
  struct Config {
    int powertrain_bus = 0;  // bus of SPEED, PCM_CRUISE, ...; -1: any bus
    int radar_bus = 1;       // bus of TRACK_A/B (0x180-0x19F); -1: any bus
  };
  VehicleStateAssembler();
  explicit VehicleStateAssembler(const Config& config);

  // Feeds one frame. Returns the topics (bits of dbc::topics) with a new value to publish,
  // per the topic map's publish_on (dbc/topics.yaml).
  uint32_t onFrame(const Frame& frame);

  const VehicleStateData& vehicleState() const { return vehicle_; }
  const CruiseStateData& cruiseState() const { return cruise_; }
  const LeadVehicleData& leadVehicle() const { return lead_; }
  const RadarCycleData& radarCycle() const { return completed_cycle_; }  // the last complete cycle
  const RxCounters& counters() const { return counters_; }

 private:
  void apply(const dbc::Speed& m, double t_s);
  void apply(const dbc::WheelSpeeds& m, double t_s);
  void apply(const dbc::PcmCruise& m, double t_s);
  void apply(const dbc::PcmCruise2& m, double t_s);
  void apply(const dbc::GearPacket& m, double t_s);
  void apply(const dbc::DsuCruise& m, double t_s);
  void applyTrackA(int index, bool valid, bool new_track, double long_m, double lat_m,
                   double rel_mps, double t_s, uint32_t* publish);
  void applyTrackB(int index, double rel_accel, double score);
  void updateControlsAllowed();
  bool finishCycle();  // false when no TRACK_A arrived since the last cycle

  Config config_;
  VehicleStateData vehicle_;
  CruiseStateData cruise_;
  LeadVehicleData lead_;
  RadarCycleData building_cycle_, completed_cycle_;
  uint32_t seen_a_ = 0, seen_b_ = 0;  // TRACK_A / TRACK_B indices received in building_cycle_
  RxCounters counters_;
};

}  // namespace can_to_ros
