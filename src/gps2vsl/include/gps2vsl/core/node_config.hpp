// Everything the gps2vsl node is configured with, and the rules its values must obey. The
// defaults written in these structs are the only ones: the nodelet reads overrides of them
// (ROS parameters of the same names), launch/gps2vsl_params.yaml is checked against them by a
// test, and README.md lists each with its range.
#pragma once

#include "gps2vsl/core/feed_client.hpp"
#include "gps2vsl/core/vsl_feed.hpp"
#include "gps2vsl/core/vsl_state_estimator.hpp"

#include <middleway_common/param_check.h>
#include <middleway_common/topic_rate.h>

#include <string>

namespace gps2vsl {

struct NodeConfig {
  EstimatorConfig estimator;
  FeedClientConfig feed;
  FeedFormat format;
  LimitRule rule;
  double fetch_period_s = 5.0;    // plus one fetch on every gantry change
  double publish_rate_hz = 10.0;  // /vsl/state, whatever the feed does
  bool deployed_topics = false;   // also the deployed system's topic names
  // Simulation only (launch/sim.launch; never on the car: it blocks the callback thread on the
  // network). Every fetch starts on a timer tick (a gantry change asks for one at the next
  // tick), asks the feed for the limits at that tick's ROS time (`?at_s=`, vsl_feed_server
  // --clock request), and the tick waits for the answer and applies it before publishing. The
  // simulator waits for each tick's /vsl/state, so a changed limit reaches the stack on the
  // same simulated cycle at any speed of the machine.
  bool lockstep = false;
  // /gps/fix on /diagnostics (not behaviour: gps_timeout_s decides when the fix is lost). The
  // receivers seen run at 5 Hz (bags/gps_i24_wb_eb.bag) and 10 Hz (the simulator).
  middleway::TopicRate gps_fix{4.0, 12.0, 1.0};
  // Corridor tables; empty: the package's own data/ (the ROS layer knows where that is).
  std::string mm_locations_file, gantries_file, polygon_file;

  // Every numeric value finite and in its range, and the rules across parameters. Also the
  // URL scheme (the client refuses anything but http/https).
  middleway::ParamCheck validate() const;
};

// Calls f(name, field) for every parameter of the node except feed_layout (an enum: read as
// its name, see to_string(FeedLayout)). The one list of parameter names, used by the nodelet to
// read overrides and by gps2vsl_print_defaults to print the defaults.
template <class F>
void for_each_parameter(NodeConfig& c, F&& f) {
  f("feed_url", c.feed.url);
  f("feed_id_field", c.format.id_field);
  f("feed_mph_field", c.format.mph_field);
  f("fetch_period_s", c.fetch_period_s);
  f("staleness_s", c.estimator.staleness_s);
  f("connect_timeout_s", c.feed.connect_timeout_s);
  f("total_timeout_s", c.feed.total_timeout_s);
  f("max_body_bytes", c.feed.max_body_bytes);
  f("verify_tls", c.feed.verify_tls);
  f("ca_file", c.feed.ca_file);
  f("min_mph", c.rule.min_mph);
  f("max_mph", c.rule.max_mph);
  f("step_mph", c.rule.step_mph);
  f("publish_rate_hz", c.publish_rate_hz);
  f("gps_timeout_s", c.estimator.gps_timeout_s);
  f("heading_min_distance_m", c.estimator.heading.min_distance_m);
  f("direction_max_angle_deg", c.estimator.direction_max_angle_deg);
  f("gantry_range_m", c.estimator.selector.range_m);
  f("gps_max_speed_mps", c.estimator.gps.max_speed_mps);
  f("gps_jump_slack_m", c.estimator.gps.jump_slack_m);
  f("deployed_topics", c.deployed_topics);
  f("lockstep", c.lockstep);
  f("mm_locations_file", c.mm_locations_file);
  f("gantries_file", c.gantries_file);
  f("polygon_file", c.polygon_file);
  f("gps_fix_min_rate_hz", c.gps_fix.min_rate_hz);
  f("gps_fix_max_rate_hz", c.gps_fix.max_rate_hz);
  f("gps_fix_max_stamp_age_s", c.gps_fix.max_stamp_age_s);
}

}  // namespace gps2vsl
