#include "can_to_ros/core/receiver_config.h"

namespace can_to_ros {

middleway::ParamCheck ReceiverConfig::validate() const {
  middleway::ParamCheck c;
  c.range("rate", rate, 0.0, 1000.0);
  c.above("clock_period_s", clock_period_s, 0.0, 1.0);
  c.range("start_delay_s", start_delay_s, 0.0, 60.0);
  c.above("rx_timeout_s", rx_timeout_s, 0.0, 60.0);
  c.integer("powertrain_bus", assembler.powertrain_bus, -1, 15);
  c.integer("radar_bus", assembler.radar_bus, -1, 15);
  const std::string& s = source.source;
  c.require(s == "candump" || s == "csv" || s == "topic" || s == "socketcan",
            "parameter 'source' = '" + s + "': must be candump, csv, topic or socketcan");
  c.require(!((s == "candump" || s == "csv") && source.file.empty()),
            "parameter 'file' is empty: source '" + s + "' needs the log file");
  c.require(s != "topic" || !frame_topic.empty(), "parameter 'frame_topic' is empty");
  return c;
}

}  // namespace can_to_ros
