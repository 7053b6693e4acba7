// A generated message struct -> a Frame ready to send (SocketCAN sink, the simulator's bus).
#pragma once

#include <cstdint>

#include "can_to_ros/core/frame.h"

namespace can_to_ros {

// Fills *frame with M's id and length, the encoded payload (Toyota checksum computed) and the
// given stamp and bus. Returns false when a value had to be saturated to fit its field.
template <class M>
bool encodeFrame(const M& message, double stamp_s, uint8_t bus, Frame* frame) {
  *frame = Frame{};
  frame->stamp_s = stamp_s;
  frame->bus = bus;
  frame->id = M::kId;
  frame->is_extended = M::kExtended;
  frame->dlc = M::kLength;
  return message.encode(frame->data.data());
}

}  // namespace can_to_ros
