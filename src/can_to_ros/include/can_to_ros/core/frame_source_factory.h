// Makes the frame source a `source` parameter names. ROS-free; the ROS layer feeds "topic"
// sources itself. The SocketCAN work adds its branch here (CAN_TO_ROS_HAVE_SOCKETCAN, set by
// cmake/vehicle_io.cmake).
#pragma once

#include <memory>
#include <string>

#include "can_to_ros/core/frame.h"

namespace can_to_ros {

struct FrameSourceParams {
  std::string source;       // "candump" | "csv" | "topic" (| "socketcan")
  std::string file;         // log file for candump/csv ("-": standard input)
  std::string interface;    // SocketCAN interface(s), e.g. "can0" or "can0,can1"
  // SocketCAN kernel id filter: "" or "none" every frame, "topics" the ids the topic map
  // decodes, or a list such as "0xB4,0x1D2".
  std::string socketcan_id_filter;
  size_t queue_capacity = 4096;  // "topic": frames buffered before the oldest is dropped
};

// nullptr and *error set when the source is unknown or cannot be opened.
std::unique_ptr<FrameSource> makeFrameSource(const FrameSourceParams& params, std::string* error);

}  // namespace can_to_ros
