// Plain structs of the core <-> can_to_ros messages (ROS layer only; needs roscpp and the
// generated messages). Stamps come from the frames.
#pragma once

#include <ros/time.h>

#include "can_to_ros/CanFrame.h"
#include "can_to_ros/CruiseState.h"
#include "can_to_ros/LeadVehicle.h"
#include "can_to_ros/RadarTracks.h"
#include "can_to_ros/VehicleState.h"
#include "can_to_ros/core/vehicle_state_assembler.h"

namespace can_to_ros {

// The one DriveMode (core/drive_mode.h) is VehicleState's DRIVE_MODE_* constants.
static_assert(static_cast<uint8_t>(DriveMode::kNormal) == VehicleState::DRIVE_MODE_NORMAL, "DriveMode");
static_assert(static_cast<uint8_t>(DriveMode::kSport) == VehicleState::DRIVE_MODE_SPORT, "DriveMode");
static_assert(static_cast<uint8_t>(DriveMode::kEco) == VehicleState::DRIVE_MODE_ECO, "DriveMode");

inline ros::Time toRosTime(double t_s) {
  ros::Time t;
  t.fromSec(t_s > 0 ? t_s : 0.0);
  return t;
}

inline CanFrame toMsg(const Frame& f) {
  CanFrame m;
  m.header.stamp = toRosTime(f.stamp_s);
  m.bus = f.bus;
  m.id = f.id;
  m.is_extended = f.is_extended;
  m.is_error = f.is_error;
  m.dlc = f.dlc;
  const size_t n = f.dlc <= f.data.size() ? f.dlc : f.data.size();
  m.data.assign(f.data.begin(), f.data.begin() + n);
  return m;
}

inline Frame fromMsg(const CanFrame& m) {
  Frame f;
  f.stamp_s = m.header.stamp.toSec();
  f.bus = m.bus;
  f.id = m.id;
  f.is_extended = m.is_extended;
  f.is_error = m.is_error;
  const size_t n = m.data.size() < f.data.size() ? m.data.size() : f.data.size();
  std::copy(m.data.begin(), m.data.begin() + n, f.data.begin());
  f.dlc = static_cast<uint8_t>(n);  // the payload we hold, whatever dlc claims
  return f;
}

inline VehicleState toMsg(const VehicleStateData& v, const std::string& frame_id) {
  VehicleState m;
  m.header.stamp = toRosTime(v.stamp_s);
  m.header.frame_id = frame_id;
  m.speed_mps = v.speed_mps;
  m.wheel_speed_fl_mps = v.wheel_speed_fl_mps;
  m.wheel_speed_fr_mps = v.wheel_speed_fr_mps;
  m.wheel_speed_rl_mps = v.wheel_speed_rl_mps;
  m.wheel_speed_rr_mps = v.wheel_speed_rr_mps;
  m.drive_mode = static_cast<uint8_t>(v.drive_mode);
  m.brake_pressed = v.brake_pressed;
  m.gas_released = v.gas_released;
  return m;
}

inline CruiseState toMsg(const CruiseStateData& c, const std::string& frame_id) {
  CruiseState m;
  m.header.stamp = toRosTime(c.stamp_s);
  m.header.frame_id = frame_id;
  m.main_on = c.main_on;
  m.engaged = c.engaged;
  m.cruise_state = c.cruise_state;
  m.controls_allowed = c.controls_allowed;
  m.set_speed_mps = c.set_speed_mps;
  return m;
}

inline LeadVehicle toMsg(const LeadVehicleData& l, const std::string& frame_id) {
  LeadVehicle m;
  m.header.stamp = toRosTime(l.stamp_s);
  m.header.frame_id = frame_id;
  m.valid = l.valid;
  m.distance_m = l.distance_m;
  m.rel_speed_mps = l.rel_speed_mps;
  return m;
}

inline RadarTracks toMsg(const RadarCycleData& c, const std::string& frame_id) {
  RadarTracks m;
  m.header.stamp = toRosTime(c.stamp_s);
  m.header.frame_id = frame_id;
  m.tracks.resize(c.tracks.size());
  for (size_t i = 0; i < c.tracks.size(); ++i) {
    const RadarTrackData& t = c.tracks[i];
    RadarTrack& r = m.tracks[i];
    r.index = t.index;
    r.valid = t.valid;
    r.new_track = t.new_track;
    r.long_dist_m = t.long_dist_m;
    r.lat_dist_m = t.lat_dist_m;
    r.rel_speed_mps = t.rel_speed_mps;
    r.rel_accel_mps2 = t.rel_accel_mps2;
    r.score = t.score;
  }
  return m;
}

}  // namespace can_to_ros
