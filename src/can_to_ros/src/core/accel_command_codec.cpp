// ACC_CONTROL (0x343) and ACC_HUD (0x411) through the generated codec.
// ACC_CONTROL as the deployed system set it (libpanda's buildACC_CONTROL), with the Toyota
// checksum the codec computes: ACCEL_CMD = command / 0.001, ACC_TYPE 1, the two bits opendbc names
// ALLOW_LONG_PRESS set (libpanda's SET_ME_X3), PERMIT_BRAKING / RELEASE_STANDSTILL / MINI_CAR set
// while in control and cleared otherwise, CANCEL_REQ on request, everything else 0.
#include <cmath>

#include "can_to_ros/core/accel_command.h"
#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/core/encode.h"

namespace can_to_ros {

Frame encodeAccControl(const AccControlCommand& command, uint8_t bus) {
  // The last line of defence: whatever the caller computed, nothing outside the vehicle's
  // authority (and no NaN) reaches the payload; such a command goes out neutral.
  const bool usable = std::isfinite(command.accel_mps2) && command.accel_mps2 >= kVehicleMinAccel_mps2 &&
                      command.accel_mps2 <= kVehicleMaxAccel_mps2;
  dbc::AccControl m;
  m.accel_cmd = usable ? command.accel_mps2 : 0.0;
  m.acc_type = 1;
  m.allow_long_press = 3;
  m.permit_braking = usable && command.actuate;
  m.release_standstill = usable && command.actuate;
  m.mini_car = usable && command.actuate;
  m.cancel_req = command.cancel;
  Frame f;
  encodeFrame(m, 0.0, bus, &f);
  return f;
}

// ACC_HUD (0x411, strym's name; opendbc's PCS_HUD): FCW is the chime. The SET_ME_X20 /
// SET_ME_X10 / SET_ME_X80 constants as openpilot's create_fcw_command set them when it used this
// layout (in opendbc's newer layout 0x80 at bit 55 is PCS_SENSITIVITY "mid", and PCS_INDICATOR /
// PCS_OFF stay 0: "PCS enabled"; we do not turn the car's pre-collision system off).
Frame encodeAccHud(bool fcw, uint8_t bus) {
  dbc::AccHud m;
  m.fcw = fcw;
  m.set_me_x20 = 0x20;
  m.set_me_x10 = 0x10;
  m.set_me_x80 = 0x80;
  Frame f;
  encodeFrame(m, 0.0, bus, &f);
  return f;
}

}  // namespace can_to_ros
