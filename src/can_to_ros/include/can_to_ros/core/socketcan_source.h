// SocketCAN behind the frame-source factory (frame_source_factory.h, source "socketcan"):
// one or several interfaces ("can0" or "can0,can1"; the position in the list is the Frame's
// bus index, so on the RAV4 "can0,can1" gives powertrain 0 and radar 1), read by one
// SocketCanBusSet that polls them all. ROS-free.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "can_to_ros/core/frame_source_factory.h"
#include "can_to_ros/core/socketcan.h"

namespace can_to_ros {

// Several SocketCanSources read as one: poll() over their sockets, frames in kernel order per
// bus, buses served round robin. Each keeps its own reconnect and counters.
class SocketCanBusSet : public FrameSource {
 public:
  explicit SocketCanBusSet(const std::vector<SocketCanOptions>& buses);
  ReadStatus read(Frame* frame, double timeout_s) override;
  std::string describe() const override;
  size_t size() const { return buses_.size(); }
  const SocketCanSource& bus(size_t i) const { return *buses_[i]; }

 private:
  std::vector<std::unique_ptr<SocketCanSource>> buses_;
  std::vector<bool> ready_;  // readable at the last poll
  size_t next_ = 0;
};

// "can0,can1" -> one SocketCanOptions per interface, bus = position. ids: kernel filter for
// every bus (empty: all frames).
std::vector<SocketCanOptions> parseSocketCanInterfaces(const std::string& interfaces,
                                                       const std::vector<uint32_t>& ids);

// The ids of the project DBC's messages that feed a typed topic (the topic map), for
// FrameSourceParams::socketcan_id_filter == "topics".
std::vector<uint32_t> topicMapIds();

// The factory's socketcan branch. A missing interface is not an error here: the source keeps
// retrying and says why in its status (see socketCanDiagnostics).
std::unique_ptr<FrameSource> makeSocketCanSource(const FrameSourceParams& params, std::string* error);

// For a SocketCAN source (single or set): key/values per bus (status, counters) and, when a
// bus is not receiving, *problem set to why. Returns false for any other source. Safe to call
// from another thread than the reader.
bool socketCanDiagnostics(const FrameSource* source,
                          std::vector<std::pair<std::string, std::string>>* values,
                          std::string* problem);

}  // namespace can_to_ros
