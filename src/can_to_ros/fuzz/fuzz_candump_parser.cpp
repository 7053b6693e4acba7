// libFuzzer: arbitrary text through the candump log source (line parser and block reader). The
// reader must give the same frames and counts whatever its block size: the input is read once in
// one block and once in blocks of 1-16 bytes (the first input byte chooses), with a 512-byte line
// limit both times (a 64-byte CAN FD line fits).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "can_to_ros/core/log_sources.h"

namespace {
std::vector<can_to_ros::Frame> readAll(const std::string& text, size_t block, can_to_ros::LogCounters* c) {
  std::istringstream in(text);
  can_to_ros::LogFrameSource src(in, can_to_ros::LogFormat::kCandump, "fuzz", block, 512);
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
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t small = 1 + data[0] % 16;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  can_to_ros::LogCounters a, b;
  const auto fa = readAll(text, 4096, &a);  // -max_len=4096: one block
  const auto fb = readAll(text, small, &b);
  if (fa.size() != fb.size() || a.lines != b.lines || a.bad_lines != b.bad_lines || a.skipped != b.skipped ||
      a.first_bad_line != b.first_bad_line || a.first_bad_reason != b.first_bad_reason)
    __builtin_trap();
  for (size_t i = 0; i < fa.size(); ++i)
    if (fa[i].id != fb[i].id || fa[i].dlc != fb[i].dlc || fa[i].stamp_s != fb[i].stamp_s ||
        std::memcmp(fa[i].data.data(), fb[i].data.data(), fa[i].dlc) != 0)
      __builtin_trap();
  return 0;
}
