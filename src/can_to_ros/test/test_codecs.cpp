#include "test_codecs.h"

#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/dbc/codec_strym_scales.h"
#include "can_to_ros/dbc/edge_cases.h"
#if CAN_TO_ROS_HAVE_PUBLIC
#include "can_to_ros/dbc/opendbc_nodsu_pt.h"
#include "can_to_ros/dbc/opendbc_tss2_adas.h"
#include "can_to_ros/dbc/strym_rav4_2019.h"
#endif

namespace can_to_ros {
namespace test {

#define CAN_TO_ROS_TEST_CODEC(ns) TestCodec{#ns, ns::messages(), ns::kMessageCount, &ns::findMessage}

const std::vector<TestCodec>& testCodecs() {
  static const std::vector<TestCodec> all = {
      CAN_TO_ROS_TEST_CODEC(dbc), CAN_TO_ROS_TEST_CODEC(dbc_strym_scales), CAN_TO_ROS_TEST_CODEC(edge_dbc),
#if CAN_TO_ROS_HAVE_PUBLIC
      CAN_TO_ROS_TEST_CODEC(opendbc_tss2_adas), CAN_TO_ROS_TEST_CODEC(opendbc_nodsu_pt),
      CAN_TO_ROS_TEST_CODEC(strym_rav4_2019),
#endif
  };
  return all;
}

const TestCodec* findTestCodec(const std::string& ns) {
  for (const TestCodec& c : testCodecs())
    if (c.ns == ns) return &c;
  return nullptr;
}

}  // namespace test
}  // namespace can_to_ros
