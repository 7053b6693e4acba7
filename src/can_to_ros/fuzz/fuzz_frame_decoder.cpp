// libFuzzer: any id / length / payload through the typed dispatch, the generic decoder, the
// assembler and can_decode's JSON writer of the project codec; must never crash, read out of
// bounds, invoke UB or write more JSON than FrameJsonWriter::bound() promised.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "can_to_ros/core/codec_registry.h"
#include "can_to_ros/core/frame_json.h"
#include "can_to_ros/core/vehicle_state_assembler.h"
#include "can_to_ros/dbc/codec.h"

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
  // JSON of the frame with any stamp (nan, inf, subnormal, huge) and the error flag from the payload
  static const can_to_ros::FrameJsonWriter json(can_to_ros::compiledDbcs().front());
  can_to_ros::Frame j = f;
  if (n >= 8) std::memcpy(&j.stamp_s, data, sizeof j.stamp_s);
  j.is_error = n >= 9 && (data[8] & 1);
  std::vector<char> buf(json.bound(j) + 1, '\0');
  buf.back() = '\x7f';  // a canary one past the bound
  can_to_ros::codec::DecodeStatus st;
  const char* end = json.write(j, buf.data(), &st);
  if (end > buf.data() + buf.size() - 1 || buf.back() != '\x7f') __builtin_trap();
  if (buf[0] != '{' || end[-1] != '}') __builtin_trap();
  if (const auto* m = can_to_ros::dbc::findMessage(f.id, f.is_extended)) {
    std::vector<can_to_ros::codec::SignalValue> v(m->n_signals);
    if (m->decode(f.data.data(), f.dlc, v.data()) == can_to_ros::codec::DecodeStatus::kOk) {
      uint8_t out[64];
      m->encode(v.data(), out);
    }
  }
  return 0;
}
