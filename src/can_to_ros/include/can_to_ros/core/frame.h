// A CAN frame with its receive stamp, and the interfaces every frame source and sink
// implements (candump and CSV logs, SocketCAN, the simulator's bus). ROS-free.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace can_to_ros {

struct Frame {
  double stamp_s = 0.0;  // receive time in seconds (kernel stamp, log time or sim time)
  uint8_t bus = 0;       // bus index; 0 powertrain, 1 radar on the RAV4
  uint32_t id = 0;
  bool is_extended = false;
  bool is_error = false;  // an error frame; id holds the error class bits
  uint8_t dlc = 0;        // payload length in bytes (0..8 classic, up to 64 for CAN FD)
  std::array<uint8_t, 64> data{};
};

enum class ReadStatus {
  kFrame,    // *frame holds the next frame
  kTimeout,  // nothing arrived within the timeout (live sources only)
  kEnd,      // the log is exhausted
  kError,    // the source failed; describe() / the source's counters say why
};

// Where frames come from. read() blocks for at most timeout_s (live sources) and never
// throws on bad input: log sources count and skip bad lines and keep reading.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual ReadStatus read(Frame* frame, double timeout_s) = 0;
  virtual std::string describe() const = 0;
};

// Where frames go (SocketCAN on the car, the simulator's bus). send() returns false when the
// frame was not put on the bus.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual bool send(const Frame& frame) = 0;
  virtual std::string describe() const = 0;
};

}  // namespace can_to_ros
