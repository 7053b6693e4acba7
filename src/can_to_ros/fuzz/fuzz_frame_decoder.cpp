// libFuzzer: any id / length / payload through the typed dispatch, the generic decoder and the
// assembler of the project codec; must never crash, read out of bounds or invoke UB.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/core/vehicle_state_assembler.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  static can_to_ros::VehicleStateAssembler assembler;
  can_to_ros::Frame f;
  // id from the first two bytes, folded onto the DBC's ids half of the time
  const uint16_t sel = static_cast<uint16_t>(data[0] | (data[1] << 8));
  const auto* msgs = can_to_ros::dbc::messages();
  f.id = (sel & 1) ? msgs[(sel >> 1) % can_to_ros::dbc::kMessageCount].id : (sel >> 1) & 0x7FF;
  f.bus = data[2] & 1;
  f.is_extended = (data[2] & 2) != 0;
  f.dlc = static_cast<uint8_t>(data[3] % 10);  // 0..9: wrong lengths included (9 > classic)
  size -= 4;
  data += 4;
  const size_t n = size < f.data.size() ? size : f.data.size();
  std::memcpy(f.data.data(), data, n);
  f.stamp_s = 1.0;
  if (f.dlc > 8) f.dlc = 8 + static_cast<uint8_t>(n % 8);
  assembler.onFrame(f);
  if (const auto* m = can_to_ros::dbc::findMessage(f.id, f.is_extended)) {
    std::vector<can_to_ros::codec::SignalValue> v(m->n_signals);
    if (m->decode(f.data.data(), f.dlc, v.data()) == can_to_ros::codec::DecodeStatus::kOk) {
      uint8_t out[64];
      m->encode(v.data(), out);
    }
  }
  return 0;
}
