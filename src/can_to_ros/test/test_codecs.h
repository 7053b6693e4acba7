// Every codec the tests exercise (the project's DBCs, the edge-case DBC and, when setup fetched
// them, the public opendbc TSS2 DBCs), by the namespace name the differential test uses.
#pragma once

#include <string>
#include <vector>

#include "can_to_ros/core/codec_runtime.h"

namespace can_to_ros {
namespace test {

struct TestCodec {
  std::string ns;
  const codec::MessageInfo* messages;
  int count;
  const codec::MessageInfo* (*find)(uint32_t id, bool extended);
};

const std::vector<TestCodec>& testCodecs();
const TestCodec* findTestCodec(const std::string& ns);

}  // namespace test
}  // namespace can_to_ros
