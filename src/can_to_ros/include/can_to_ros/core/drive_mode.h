// The driver's drive mode (GEAR_PACKET SPORT_ON / ECON_ON): the one definition in the workspace.
// Values are VehicleState.msg's DRIVE_MODE_* constants; the ROS layer static_asserts that.
#pragma once

#include <cstdint>

namespace can_to_ros {

enum class DriveMode : std::uint8_t { kNormal = 0, kSport = 1, kEco = 2 };

}  // namespace can_to_ros
