// The virtual RAV4's CAN bus, through the project's generated codec (can_to_ros::dbc):
// SPEED, WHEEL_SPEEDS, PCM_CRUISE, PCM_CRUISE_2, GEAR_PACKET, DSU_CRUISE on bus 0 and the
// radar's TRACK_A_i/TRACK_B_i on bus 1, each at its own rate, with the Toyota checksum the
// codec computes and the radar's rolling COUNTER. Also decodes the stack's ACC_CONTROL.
#pragma once

// can_to_ros::DriveMode: on main still defined in vehicle_state_assembler.h as well as in
// core/drive_mode.h (one of them per translation unit); switch to core/drive_mode.h once the
// assembler includes it.
#include <can_to_ros/core/vehicle_state_assembler.h>

#include <array>
#include <vector>

#include "can_to_ros/core/frame.h"
#include "middleway_sim/core/radar_model.h"

namespace middleway_sim {

// The drive mode is can_to_ros's (one definition in the workspace).
using DriveMode = can_to_ros::DriveMode;

// What the car's ECUs report, in SI units (converted to the DBC's units when encoded).
struct CarCanState {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;     // PCM_CRUISE.ACCEL_NET
  bool main_on = true;
  bool cruise_active = false;
  int cruise_state = 0;        // PCM_CRUISE.CRUISE_STATE (8 = engaged, as the deployment read it)
  double set_speed_mps = 0.0;  // sent in whole km/h, as the car does
  bool gas_released = true;
  bool brake_pressed = false;
  DriveMode drive_mode = DriveMode::kNormal;
  LeadSim lead;
  std::array<RadarTrackSim, RadarModel::kSlots> tracks{};
  bool radar_on = true;        // false: no TRACK frames and no DSU_CRUISE (radar dropout)
};

struct MessageRate {
  const char* name;
  double hz;
};

class CanEmitter {
 public:
  // Rates (Hz) of the messages, as openpilot's Toyota interface expects them (carstate checks;
  // 0x365 at the step of its STATIC_DSU_MSGS); SPEED's 50 Hz is this simulator's assumption.
  static constexpr double kSpeedHz = 50.0, kWheelSpeedsHz = 80.0, kPcmCruiseHz = 33.0,
                          kPcmCruise2Hz = 33.0, kGearPacketHz = 1.0, kDsuCruiseHz = 5.0,
                          kRadarHz = 20.0;
  static constexpr uint8_t kPowertrainBus = 0, kRadarBus = 1;

  // Frames due in (last call, t_s], stamped at their due times, encoding `state` (the car's
  // state now; the simulation calls this every step, far faster than any message rate).
  std::vector<can_to_ros::Frame> frames_due(double t_s, const CarCanState& state);
  // One SPEED frame of the state.
  static can_to_ros::Frame encode_speed(double t_s, const CarCanState& s);

  uint64_t frames_sent() const { return frames_sent_; }
  uint64_t saturated() const { return saturated_; }  // values the codec had to clamp
  uint8_t radar_counter() const { return radar_counter_; }

 private:
  void emit(std::vector<can_to_ros::Frame>* out, double t_s, const CarCanState& s, int which);
  std::array<double, 7> next_due_{};
  bool started_ = false;
  uint8_t radar_counter_ = 0;
  uint64_t frames_sent_ = 0;
  uint64_t saturated_ = 0;
};

// The command decoded from one ACC_CONTROL frame.
struct AccCommand {
  bool ok = false;          // right id, length and checksum
  double accel_mps2 = 0.0;
  bool cancel_req = false;
  const char* error = "";
};
AccCommand decode_acc_control(const can_to_ros::Frame& frame);

}  // namespace middleway_sim
