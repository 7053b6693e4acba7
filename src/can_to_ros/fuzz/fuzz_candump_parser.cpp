// libFuzzer: arbitrary text through the candump log source (log_source_fuzz.h).
#include "log_source_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return can_to_ros_fuzz::fuzzLogSource(data, size, can_to_ros::LogFormat::kCandump);
}
