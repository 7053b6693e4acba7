// A frame source fed from outside (the simulator's /sim/can/frames topic, a test): push()
// from one thread, read() from another. ROS-free.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>

#include "can_to_ros/core/frame.h"

namespace can_to_ros {

class QueueFrameSource : public FrameSource {
 public:
  explicit QueueFrameSource(size_t capacity = 4096, std::string name = "queue");

  // Adds a frame; when the queue is full the oldest frame is dropped (and counted), so a
  // stalled reader sees the newest data.
  void push(const Frame& frame);
  // No more frames: read() returns kEnd once the queue is drained.
  void close();

  ReadStatus read(Frame* frame, double timeout_s) override;
  std::string describe() const override;
  uint64_t dropped() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Frame> queue_;
  size_t capacity_;
  std::string name_;
  bool closed_ = false;
  uint64_t dropped_ = 0;
};

}  // namespace can_to_ros
