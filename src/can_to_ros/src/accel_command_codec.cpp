// ACC_CONTROL (0x343) encoding. Fields as the deployed system set them (libpanda's
// buildACC_CONTROL, 2021): ACCEL_CMD = command / 0.001, ACC_TYPE 1, bits 16-17 set
// (ALLOW_LONG_PRESS in opendbc's naming), PERMIT_BRAKING / RELEASE_STANDSTILL / MINI_CAR set
// while in control and cleared otherwise, CANCEL_REQ on request, Toyota checksum in byte 7.
#include <algorithm>
#include <cmath>

#include "can_to_ros/accel_command.h"

namespace can_to_ros {

Frame encodeAccControl(const AccControlCommand& command, uint8_t bus) {
  Frame f;
  f.bus = bus;
  f.id = kAccControlId;
  f.dlc = 8;
  // ACCEL_CMD : 7|16@0- (0.001,0): big-endian signed raw in bytes 0-1.
  const double a = std::isfinite(command.accel_mps2) ? command.accel_mps2 : 0.0;
  const long raw_l = std::lround(std::min(std::max(a, -20.0), 20.0) / 0.001);
  const uint16_t raw = static_cast<uint16_t>(static_cast<int16_t>(raw_l));
  f.data[0] = static_cast<uint8_t>(raw >> 8);
  f.data[1] = static_cast<uint8_t>(raw & 0xFF);
  f.data[2] = 0x03                               // ALLOW_LONG_PRESS : 17|2 = 3 (deployed SET_ME_X3)
              | (1u << 6)                         // ACC_TYPE : 23|2 = 1
              | (command.actuate ? (1u << 5) : 0u);  // MINI_CAR : 21|1
  f.data[3] = (command.cancel ? 1u : 0u)           // CANCEL_REQ : 24|1
              | (command.actuate ? (1u << 6) : 0u)   // PERMIT_BRAKING : 30|1
              | (command.actuate ? (1u << 7) : 0u);  // RELEASE_STANDSTILL : 31|1
  // Toyota checksum (byte 7): len + id bytes + payload bytes 0..6, modulo 256.
  unsigned sum = f.dlc + (f.id & 0xFF) + (f.id >> 8);
  for (int i = 0; i < 7; ++i) sum += f.data[i];
  f.data[7] = static_cast<uint8_t>(sum & 0xFF);
  return f;
}

}  // namespace can_to_ros
