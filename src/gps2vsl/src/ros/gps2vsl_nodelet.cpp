// ROS layer of gps2vsl: owns topics, parameters, time and diagnostics; all logic is in
// gps2vsl_core. The feed is fetched by FeedClient's worker thread: callbacks here only raise
// a request flag and take in finished results.
#include "gps2vsl/core/feed_client.hpp"
#include "gps2vsl/core/node_config.hpp"
#include "gps2vsl/core/vsl_state_estimator.hpp"

#include <diagnostic_updater/diagnostic_updater.h>
#include <gps2vsl/VslState.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/package.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Int32.h>

#include <middleway_common/ros_params.h>
#include <middleway_common/topic_watch.h>
#include <middleway_common/units.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace gps2vsl {

// Python reads the units and directions from the message's constants: they must be these.
// (gencpp makes float64 constants non-constexpr, so the values come from VslState.msg itself,
// read by CMake into GPS2VSL_MSG_*.)
static_assert(GPS2VSL_MSG_MPS_PER_MPH == middleway::units::kMpsPerMph, "VslState.MPS_PER_MPH != units.h");
static_assert(GPS2VSL_MSG_METERS_PER_MILE == middleway::units::kMetersPerMile, "VslState.METERS_PER_MILE != units.h");
static_assert(gps2vsl::VslState::DIRECTION_UNKNOWN == static_cast<int>(Direction::Unknown), "VslState.DIRECTION_*");
static_assert(gps2vsl::VslState::DIRECTION_EAST == static_cast<int>(Direction::East), "VslState.DIRECTION_*");
static_assert(gps2vsl::VslState::DIRECTION_WEST == static_cast<int>(Direction::West), "VslState.DIRECTION_*");

class Gps2VslNodelet : public nodelet::Nodelet {
 public:
  ~Gps2VslNodelet() override { client_.reset(); }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // Defaults are NodeConfig's; parameters override them. Nothing starts on a bad value.
    NodeConfig cfg;
    middleway::ParamReader reader(pnh);
    for_each_parameter(cfg, [&reader](const char* name, auto& field) { reader.get(name, field); });
    std::string layout = to_string(cfg.format.layout);
    reader.get("feed_layout", layout);
    reader.declare("diagnostic_period");  // diagnostic_updater's
    reader.warnUnknown();
    middleway::ParamCheck check = cfg.validate();
    try {
      cfg.format.layout = parse_layout(layout);
    } catch (const std::invalid_argument&) {
      check.require(false, "parameter 'feed_layout' = '" + layout + "': must be 'deployed' or 'project'");
    }
    if (!middleway::acceptOrFailStart("gps2vsl", reader, check)) return;

    const std::string data = ros::package::getPath("gps2vsl") + "/data/";
    const auto or_data = [&data](const std::string& file, const char* name) { return file.empty() ? data + name : file; };
    try {
      est_ = std::make_unique<VslStateEstimator>(MileMarkerLine::from_csv_file(or_data(cfg.mm_locations_file, "mm_locations.csv")),
                                                 Geofence::from_json_file(or_data(cfg.polygon_file, "corridor_polygon.json")),
                                                 GantryMap::from_csv_file(or_data(cfg.gantries_file, "gantries.csv")),
                                                 cfg.estimator);
    } catch (const std::exception& e) {
      middleway::failStart(std::string("gps2vsl: cannot load the corridor data: ") + e.what());
      return;
    }
    format_ = cfg.format;
    rule_ = cfg.rule;
    fetch_period_s_ = cfg.fetch_period_s;
    lockstep_ = cfg.lockstep;
    // A fetch ends within total_timeout_s (libcurl); the wait is a guard against a stuck worker.
    lockstep_wait_s_ = 2.0 * cfg.feed.total_timeout_s + 1.0;
    client_ = std::make_unique<FeedClient>(cfg.feed);
    if (lockstep_)
      NODELET_WARN("gps2vsl: lockstep on (simulation only): every tick waits for its feed fetch");
    if (!cfg.feed.verify_tls) NODELET_WARN("gps2vsl: TLS certificate verification is OFF (verify_tls false)");
    NODELET_INFO("gps2vsl: %zu gantries, feed %s (%s layout), fetch every %.1f s, stale after %.1f s",
                 est_->gantries().all().size(), cfg.feed.url.c_str(), layout.c_str(), fetch_period_s_,
                 cfg.estimator.staleness_s);

    state_pub_ = nh.advertise<gps2vsl::VslState>("vsl/state", 10);
    if (cfg.deployed_topics) {
      // The deployed system's names (documented mapping in README.md).
      set_speed_pub_ = nh.advertise<std_msgs::Float64>("vsl/set_speed", 10);
      gantry_pub_ = nh.advertise<std_msgs::Int32>("vsl/latest_gantry", 10);
      in_i24_pub_ = nh.advertise<std_msgs::Bool>("vsl/in_i24", 10);
    }
    diag_.setHardwareID("gps2vsl");
    fix_watch_ = std::make_unique<middleway::WatchedTopic>(nh.resolveName("gps/fix"), diag_, cfg.gps_fix);
    fix_sub_ = nh.subscribe("gps/fix", 50, &Gps2VslNodelet::onFix, this);
    diag_.add("GPS", this, &Gps2VslNodelet::diagGps);
    diag_.add("VSL feed", this, &Gps2VslNodelet::diagFeed);
    diag_.add("VSL state", this, &Gps2VslNodelet::diagState);
    timer_ = nh.createTimer(ros::Duration(1.0 / cfg.publish_rate_hz), &Gps2VslNodelet::onTimer, this);
  }

  void onFix(const sensor_msgs::NavSatFix::ConstPtr& msg) {
    fix_watch_->tick(msg->header.stamp);  // every fix received, rejected ones too
    // A driver that leaves the stamp at 0 gets the time of receipt.
    const double t_s = msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
    GpsFix fix{t_s, {msg->latitude, msg->longitude}, msg->status.status};
    std::lock_guard<std::mutex> lock(mutex_);
    const FixVerdict v = est_->on_fix(fix);
    if (v != FixVerdict::Accepted && v != FixVerdict::Reanchored) {
      NODELET_WARN_THROTTLE(10.0, "gps2vsl: fix rejected (%s); %lu rejected so far", to_string(v),
                            static_cast<unsigned long>(est_->gps_counters().rejected()));
      return;
    }
    if (v == FixVerdict::Reanchored) NODELET_WARN("gps2vsl: GPS jump confirmed; direction and gantry start over");
    if (est_->gantry_changed()) {
      // On entering a gantry's range: fetch now, not in up to 5 s (in lockstep: on the next tick).
      if (lockstep_) {
        fetch_on_tick_ = true;
      } else {
        client_->request();
        last_request_s_ = ros::Time::now().toSec();
      }
      const auto s = est_->state(t_s);
      if (s.gantry_id >= 0)
        NODELET_INFO("gps2vsl: gantry %d (MM %.2f, %s) at MM %.2f, %.0f m ahead", s.gantry_id, s.gantry_mile_marker,
                     to_string(s.direction), s.vehicle_mile_marker, s.distance_to_gantry_m);
      else
        NODELET_INFO("gps2vsl: no gantry");
    }
    last_fix_stamp_ = msg->header.stamp;
  }

  void onTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    const double now_s = now.toSec();
    std::lock_guard<std::mutex> lock(mutex_);
    if (lockstep_ && (fetch_on_tick_ || now_s - last_request_s_ >= fetch_period_s_ || now_s < last_request_s_)) {
      // The feed answers for this tick's simulated time, and the answer is applied below.
      char query[48];
      std::snprintf(query, sizeof query, "at_s=%u.%09u", now.sec, now.nsec);
      client_->request(query);
      last_request_s_ = now_s;
      fetch_on_tick_ = false;
      ++lockstep_fetches_;
      if (!client_->wait_idle(lockstep_wait_s_))
        NODELET_ERROR("gps2vsl: lockstep: no answer from the feed client within %.1f s", lockstep_wait_s_);
    }
    while (auto r = client_->poll()) {
      FetchOutcome o{now_s, r->ok, r->error, {}};
      if (!r->ok) last_fetch_detail_ = r->detail.empty() ? r->error : r->detail;
      if (r->ok) {
        o.parse = parse_feed(r->body, format_, rule_);
        o.ok = o.parse.ok;
        if (!o.parse.ok) o.error = o.parse.error;
        if (o.parse.rows_out_of_range + o.parse.rows_wrong_type + o.parse.rows_not_integer + o.parse.rows_conflicting > 0)
          NODELET_WARN_THROTTLE(10.0,
                                "gps2vsl: feed rows rejected: %zu out of range, %zu wrong type, %zu not a plain integer, "
                                "%zu conflicting",
                                o.parse.rows_out_of_range, o.parse.rows_wrong_type, o.parse.rows_not_integer,
                                o.parse.rows_conflicting);
      }
      if (!o.ok)
        NODELET_WARN_THROTTLE(10.0, "gps2vsl: feed fetch failed: %s (%s)", o.error.c_str(),
                              r->ok ? "body" : last_fetch_detail_.c_str());
      last_fetch_duration_s_ = r->duration_s;
      est_->on_fetch(o);
    }
    if (!lockstep_ && (now_s - last_request_s_ >= fetch_period_s_ || now_s < last_request_s_)) {
      client_->request();
      last_request_s_ = now_s;
    }
    const VslStateCore s = est_->state(now_s);
    gps2vsl::VslState m;
    m.header.stamp = last_fix_stamp_.isZero() ? now : last_fix_stamp_;
    m.header.frame_id = "gps";
    m.in_corridor = s.in_corridor;
    m.direction = static_cast<std::uint8_t>(s.direction);
    m.gantry_id = s.gantry_id;
    m.gantry_mile_marker = s.gantry_mile_marker;
    m.vehicle_mile_marker = s.vehicle_mile_marker;
    m.distance_to_gantry_m = s.distance_to_gantry_m;
    m.posted_limit_mps = s.posted_limit_mps;
    m.posted_limit_mph = s.posted_limit_mph;
    m.valid = s.valid;
    m.age_s = s.age_s;
    m.invalid_reason = s.invalid_reason;
    state_pub_.publish(m);
    if (set_speed_pub_) {
      std_msgs::Float64 v;
      v.data = s.valid ? s.posted_limit_mps : 0.0;
      set_speed_pub_.publish(v);
      std_msgs::Int32 g;
      g.data = s.gantry_id;
      gantry_pub_.publish(g);
      std_msgs::Bool b;
      b.data = s.in_corridor;
      in_i24_pub_.publish(b);
    }
    if (s.invalid_reason != last_reason_) {
      if (!s.valid) NODELET_WARN_THROTTLE(5.0, "gps2vsl: VSL invalid: %s", s.invalid_reason.c_str());
      else NODELET_INFO_THROTTLE(5.0, "gps2vsl: VSL valid: gantry %d, %.0f mph", s.gantry_id, s.posted_limit_mph);
      last_reason_ = s.invalid_reason;
    }
    last_state_ = s;
    diag_.update();
  }

  // Diagnostics run inside diag_.update(), under mutex_ already held by onTimer.
  void diagGps(diagnostic_updater::DiagnosticStatusWrapper& st) {
    const auto& c = est_->gps_counters();
    const bool lost = last_state_.invalid_reason.rfind("no GPS fix", 0) == 0;
    st.summary(lost ? diagnostic_msgs::DiagnosticStatus::ERROR : diagnostic_msgs::DiagnosticStatus::OK,
               lost ? last_state_.invalid_reason : "fixes arriving");
    st.add("accepted", c.accepted);
    st.add("rejected no fix", c.no_fix);
    st.add("rejected not finite", c.not_finite);
    st.add("rejected out of range", c.out_of_range);
    st.add("rejected jump", c.jump);
    st.add("jumps confirmed (re-anchored)", c.reanchored);
    st.add("heading valid", est_->heading_valid());
    st.add("heading deg", est_->heading_rad() * 180.0 / kPi);
  }

  void diagFeed(diagnostic_updater::DiagnosticStatusWrapper& st) {
    const auto& lim = est_->limits();
    const auto& c = lim.counters();
    if (!lim.has_fetched())
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no response yet");
    else if (!lim.last_error().empty())
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "last fetch failed: " + lim.last_error());
    else if (!lim.conflicts().empty())
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "conflicting rows for gantry " + std::to_string(lim.conflicts().begin()->first) + ": " +
                     lim.conflicts().begin()->second + " (its limit is invalid)");
    else
      st.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
    st.add("fetches", c.fetches);
    st.add("fetch errors", c.fetch_errors);
    st.add("rows rejected out of range", c.rows_out_of_range);
    st.add("rows rejected wrong type", c.rows_wrong_type);
    st.add("rows rejected not a plain integer", c.rows_not_integer);
    st.add("rows conflicting", c.rows_conflicting);
    st.add("rows duplicate (identical, kept)", c.rows_duplicate);
    std::string conflicts;
    for (const auto& [id, values] : lim.conflicts())
      conflicts += (conflicts.empty() ? "" : "; ") + std::to_string(id) + ": " + values;
    st.add("gantries with conflicting rows", conflicts.empty() ? "none" : conflicts);
    st.add("requests merged while busy", client_->requests_merged());
    if (lockstep_) st.add("lockstep fetches (waited for)", lockstep_fetches_);
    st.add("last fetch duration s", last_fetch_duration_s_);
    st.add("last transport error", last_fetch_detail_);
    st.add("staleness limit s", lim.staleness_s());
  }

  void diagState(diagnostic_updater::DiagnosticStatusWrapper& st) {
    const auto& s = last_state_;
    if (s.valid)
      st.summary(diagnostic_msgs::DiagnosticStatus::OK, "valid");
    else if (!s.in_corridor || s.gantry_id < 0)
      st.summary(diagnostic_msgs::DiagnosticStatus::OK, s.invalid_reason);  // nothing to know: fine
    else
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, s.invalid_reason);
    st.add("in corridor", s.in_corridor);
    st.add("direction", to_string(s.direction));
    st.add("gantry", s.gantry_id);
    st.add("vehicle mile marker", s.vehicle_mile_marker);
    st.add("posted mph", s.posted_limit_mph);
    st.add("age s", s.age_s);
  }

  std::mutex mutex_;
  std::unique_ptr<VslStateEstimator> est_;
  std::unique_ptr<FeedClient> client_;
  FeedFormat format_;
  LimitRule rule_;
  double fetch_period_s_ = 0.0 /* NodeConfig's */, last_request_s_ = -1e300, last_fetch_duration_s_ = 0.0;
  bool lockstep_ = false, fetch_on_tick_ = false;
  double lockstep_wait_s_ = 0.0;
  std::uint64_t lockstep_fetches_ = 0;
  ros::Time last_fix_stamp_;
  VslStateCore last_state_;
  std::string last_reason_, last_fetch_detail_;
  ros::Publisher state_pub_, set_speed_pub_, gantry_pub_, in_i24_pub_;
  ros::Subscriber fix_sub_;
  ros::Timer timer_;
  diagnostic_updater::Updater diag_;
  std::unique_ptr<middleway::WatchedTopic> fix_watch_;  // after diag_: its task is in diag_
};

}  // namespace gps2vsl

PLUGINLIB_EXPORT_CLASS(gps2vsl::Gps2VslNodelet, nodelet::Nodelet)
