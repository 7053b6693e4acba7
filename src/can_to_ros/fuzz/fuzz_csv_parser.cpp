// libFuzzer: arbitrary text through the CSV log source (line parser and reader).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "can_to_ros/core/log_sources.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  can_to_ros::LogFrameSource src(in, can_to_ros::LogFormat::kCsv, "fuzz");
  can_to_ros::Frame f;
  while (src.read(&f, 0) == can_to_ros::ReadStatus::kFrame) {
    if (f.dlc > f.data.size()) __builtin_trap();
  }
  return 0;
}
