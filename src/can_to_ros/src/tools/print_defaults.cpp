// can_to_ros_print_defaults: the defaults of the core config structs (the only place they are
// written) as one JSON object {"can_receiver": {...}, "accel_command_sender": {...}}, keyed by
// parameter name, for the test that checks launch files against them.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "can_to_ros/core/accel_command.h"
#include "can_to_ros/core/receiver_config.h"

int main() {
  using namespace can_to_ros;
  const ReceiverConfig r;
  const AccelSenderConfig s;
  nlohmann::json out;
  out["can_receiver"] = {
      {"source", r.source.source},
      {"file", r.source.file},
      {"interface", r.source.interface},
      {"socketcan_id_filter", r.source.socketcan_id_filter},
      {"frame_topic", r.frame_topic},
      {"rate", r.rate},
      {"publish_clock", r.publish_clock},
      {"clock_period_s", r.clock_period_s},
      {"start_delay_s", r.start_delay_s},
      {"rx_timeout_s", r.rx_timeout_s},
      {"frame_id", r.ids.frame_id},
      {"radar_frame_id", r.ids.radar_frame_id},
      {"legacy_topics", r.legacy_topics},
      {"powertrain_bus", r.assembler.powertrain_bus},
      {"radar_bus", r.assembler.radar_bus},
  };
  out["accel_command_sender"] = {
      {"min_accel_mps2", s.gate.min_accel_mps2},
      {"max_accel_mps2", s.gate.max_accel_mps2},
      {"max_command_age_s", s.gate.max_command_age_s},
      {"max_cruise_age_s", s.gate.max_cruise_age_s},
      {"engage_hold_s", s.gate.engage_hold_s},
      {"read_only", s.gate.read_only},
      {"rate_hz", s.rate_hz},
      {"bus", s.bus},
      {"sink", s.sink},
      {"iface", s.iface},
      {"reconnect_max_s", s.reconnect_max_s},
      {"allowed_ids", s.allowed_ids},
      {"fcw_chime", s.fcw_chime},
      {"fcw_repeat_s", s.fcw_repeat_s},
  };
  const auto add = [&out](const char* name, double value) { out["accel_command_sender"][name] = value; };
  middleway::forEachTopicRateParam("accel_cmd", s.accel_cmd, add);
  middleway::forEachTopicRateParam("cruise", s.cruise, add);
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
