// The candump and CSV fuzzers' one harness: arbitrary text through a log source (line parser
// and block reader) of the given format. The reader must give the same frames and counts
// whatever its block size: the input is read once in one block and once in blocks of 1-16
// bytes (the first input byte chooses), with a 512-byte line limit both times (a 64-byte CAN FD
// line fits). Every frame must be a valid CAN length with a non-negative stamp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "can_to_ros/core/log_sources.h"

namespace can_to_ros_fuzz {

inline std::vector<can_to_ros::Frame> readAll(const std::string& text, can_to_ros::LogFormat format, size_t block,
                                              can_to_ros::LogCounters* c) {
  std::istringstream in(text);
  can_to_ros::LogFrameSource src(in, format, "fuzz", block, 512);
  std::vector<can_to_ros::Frame> frames;
  can_to_ros::Frame f;
  while (src.read(&f, 0) == can_to_ros::ReadStatus::kFrame) {
    if (f.dlc > f.data.size() || !can_to_ros::isCanLength(f.dlc)) __builtin_trap();
    if (!(f.stamp_s >= 0)) __builtin_trap();
    frames.push_back(f);
  }
  *c = src.counters();
  return frames;
}

inline int fuzzLogSource(const uint8_t* data, size_t size, can_to_ros::LogFormat format) {
  if (size == 0) return 0;
  const size_t small = 1 + data[0] % 16;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  can_to_ros::LogCounters a, b;
  const auto fa = readAll(text, format, 4096, &a);  // -max_len=4096: one block
  const auto fb = readAll(text, format, small, &b);
  if (fa.size() != fb.size() || a.lines != b.lines || a.bad_lines != b.bad_lines || a.skipped != b.skipped ||
      a.first_bad_line != b.first_bad_line || a.first_bad_reason != b.first_bad_reason)
    __builtin_trap();
  for (size_t i = 0; i < fa.size(); ++i)
    if (fa[i].id != fb[i].id || fa[i].dlc != fb[i].dlc || fa[i].stamp_s != fb[i].stamp_s ||
        std::memcmp(fa[i].data.data(), fb[i].data.data(), fa[i].dlc) != 0)
      __builtin_trap();
  return 0;
}

}  // namespace can_to_ros_fuzz
