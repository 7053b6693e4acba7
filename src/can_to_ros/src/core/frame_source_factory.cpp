#include "can_to_ros/core/frame_source_factory.h"

#include <stdexcept>

#include "can_to_ros/core/log_sources.h"
#include "can_to_ros/core/queue_source.h"
#ifdef CAN_TO_ROS_HAVE_SOCKETCAN
#include "can_to_ros/core/socketcan_source.h"
#endif

namespace can_to_ros {

std::unique_ptr<FrameSource> makeFrameSource(const FrameSourceParams& p, std::string* error) {
  try {
    if (p.source == "candump") return std::make_unique<LogFrameSource>(p.file, LogFormat::kCandump);
    if (p.source == "csv") return std::make_unique<LogFrameSource>(p.file, LogFormat::kCsv);
    if (p.source == "topic") return std::make_unique<QueueFrameSource>(p.queue_capacity, "topic");
#ifdef CAN_TO_ROS_HAVE_SOCKETCAN
    if (p.source == "socketcan") return makeSocketCanSource(p, error);
#endif
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return nullptr;
  }
  if (error) *error = "unknown source '" + p.source + "' (candump, csv, topic"
#ifdef CAN_TO_ROS_HAVE_SOCKETCAN
                      ", socketcan"
#endif
                      ")";
  return nullptr;
}

}  // namespace can_to_ros
