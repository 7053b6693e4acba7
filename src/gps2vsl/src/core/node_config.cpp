#include "gps2vsl/core/node_config.hpp"

namespace gps2vsl {

middleway::ParamCheck NodeConfig::validate() const {
  middleway::ParamCheck c;
  const EstimatorConfig& e = estimator;
  // Feed. libcurl reads a timeout of 0 ms as "no timeout", so timeouts start at 10 ms.
  c.range("connect_timeout_s", feed.connect_timeout_s, 0.01, 60.0);
  c.range("total_timeout_s", feed.total_timeout_s, 0.01, 120.0);
  c.require(!(feed.connect_timeout_s > feed.total_timeout_s),
            "parameter 'connect_timeout_s' = " + middleway::ParamCheck::format(feed.connect_timeout_s) +
                ": must not exceed total_timeout_s = " + middleway::ParamCheck::format(feed.total_timeout_s) +
                " (the total includes the connect)");
  c.integer("max_body_bytes", static_cast<long long>(feed.max_body_bytes), 1024, 64LL << 20);
  c.require(feed.url.rfind("http://", 0) == 0 || feed.url.rfind("https://", 0) == 0,
            "parameter 'feed_url' = '" + feed.url + "': must start with http:// or https://");
  c.integer("feed_id_field", static_cast<long long>(format.id_field), 0, 1000);
  c.integer("feed_mph_field", static_cast<long long>(format.mph_field), 0, 1000);
  c.require(format.layout != FeedLayout::Deployed || format.id_field != format.mph_field,
            "parameters 'feed_id_field' and 'feed_mph_field' = " + std::to_string(format.id_field) +
                ": the gantry id and the limit must be different fields");
  c.range("fetch_period_s", fetch_period_s, 0.1, 600.0);
  c.above("staleness_s", e.staleness_s, 0.0, 600.0);
  c.require(!(e.staleness_s < fetch_period_s),
            "parameter 'staleness_s' = " + middleway::ParamCheck::format(e.staleness_s) +
                ": must be at least fetch_period_s = " + middleway::ParamCheck::format(fetch_period_s) +
                " (or every limit goes stale between two fetches)");
  // Posted limits.
  c.integer("min_mph", rule.min_mph, 1, 100);
  c.integer("max_mph", rule.max_mph, 1, 100);
  c.integer("step_mph", rule.step_mph, 1, 50);
  c.require(rule.min_mph <= rule.max_mph, "parameter 'min_mph' = " + std::to_string(rule.min_mph) +
                                              ": must not exceed max_mph = " + std::to_string(rule.max_mph));
  // Node and estimator.
  c.range("publish_rate_hz", publish_rate_hz, 0.1, 100.0);
  c.above("gps_timeout_s", e.gps_timeout_s, 0.0, 60.0);
  c.above("heading_min_distance_m", e.heading.min_distance_m, 0.0, 1000.0);
  // At 90 degrees or more a heading would be east and west at once.
  c.range("direction_max_angle_deg", e.direction_max_angle_deg, 1.0, 89.0);
  c.above("gantry_range_m", e.selector.range_m, 0.0, kMetersPerMile);
  c.above("gps_max_speed_mps", e.gps.max_speed_mps, 0.0, 100.0);
  c.range("gps_jump_slack_m", e.gps.jump_slack_m, 0.0, 10000.0);
  middleway::checkTopicRate(c, "gps_fix", gps_fix, 100.0, 60.0);
  return c;
}

}  // namespace gps2vsl
