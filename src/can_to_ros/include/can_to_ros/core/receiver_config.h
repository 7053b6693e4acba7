// Everything CanReceiverNodelet is configured with. The defaults here are the only ones (the
// nodelet reads overrides only); validate() holds the documented ranges. ROS-free.
#pragma once

#include <string>

#include <middleway_common/param_check.h>

#include "can_to_ros/core/frame_source_factory.h"
#include "can_to_ros/core/vehicle_state_assembler.h"

namespace can_to_ros {

// Header frame ids of the receiver's messages.
struct ReceiveFrameIds {
  std::string frame_id = "base_link";
  std::string radar_frame_id = "radar";
};

struct ReceiverConfig {
  // source: candump | csv | topic | socketcan; file: the log of candump/csv; interface: the
  // SocketCAN interface(s); socketcan_id_filter: none | topics | 0xB4,0x1D2,...
  FrameSourceParams source{"candump", "", "can0", "none"};
  std::string frame_topic = "/sim/can/frames";  // CanFrame topic of source "topic"
  double rate = 1.0;            // replay rate factor: 1 real time, N faster, 0 as fast as possible; [0, 1000]
  bool publish_clock = false;   // /clock from the log's stamps (consumers on use_sim_time)
  double clock_period_s = 0.005;  // log seconds between /clock messages; (0, 1]
  double start_delay_s = 0.0;   // wall seconds before a log replay starts; [0, 60]
  double rx_timeout_s = 1.0;    // ROS seconds without a frame before diagnostics warn; (0, 60]
  ReceiveFrameIds ids;
  bool legacy_topics = false;   // also the deployment's topic names
  VehicleStateAssembler::Config assembler;  // powertrain_bus, radar_bus: [-1 (any), 15]

  middleway::ParamCheck validate() const;
};

}  // namespace can_to_ros
