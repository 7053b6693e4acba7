// ACC_CONTROL (0x343) through the generated codec (can_to_ros::dbc::AccControl, which computes
// the Toyota checksum). Fields as the deployed system set them (libpanda's buildACC_CONTROL):
// ACCEL_CMD = command / 0.001, ACC_TYPE 1, the two bits opendbc names ALLOW_LONG_PRESS set
// (libpanda's SET_ME_X3), PERMIT_BRAKING / RELEASE_STANDSTILL / MINI_CAR set while in control
// and cleared otherwise, CANCEL_REQ on request, everything else 0.
#include <cmath>

#include "can_to_ros/accel_command.h"
#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/encode.h"

namespace can_to_ros {

Frame encodeAccControl(const AccControlCommand& command, uint8_t bus) {
  dbc::AccControl m;
  m.accel_cmd = std::isfinite(command.accel_mps2) ? command.accel_mps2 : 0.0;
  m.acc_type = 1;
  m.allow_long_press = 3;
  m.permit_braking = command.actuate;
  m.release_standstill = command.actuate;
  m.mini_car = command.actuate;
  m.cancel_req = command.cancel;
  Frame f;
  encodeFrame(m, 0.0, bus, &f);  // the gate has clamped the value well inside the field's range
  return f;
}

}  // namespace can_to_ros
