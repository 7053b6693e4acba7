// gps2vsl_print_defaults: the node's parameter defaults as one JSON object, from NodeConfig
// (the only place they are written). test/test_defaults.py compares launch/gps2vsl_params.yaml
// with it. ROS-free.
#include "gps2vsl/core/node_config.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

int main() {
  gps2vsl::NodeConfig cfg;
  nlohmann::json out;
  gps2vsl::for_each_parameter(cfg, [&out](const char* name, const auto& value) { out[name] = value; });
  out["feed_layout"] = gps2vsl::to_string(cfg.format.layout);
  std::cout << out.dump(2) << "\n";
  return 0;
}
