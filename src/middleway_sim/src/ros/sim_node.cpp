// middleway_sim node: runs the ROS-free Simulation on /clock, faster than real time.
//
// Publishes  /clock (rosgraph_msgs/Clock), /sim/can/frames (can_to_ros/CanFrame, the virtual
//            RAV4's bus), /gps/fix (sensor_msgs/NavSatFix), /sim/truth (middleway_sim/SimTruth)
// Subscribes /car/can/tx (can_to_ros/CanFrame: ACC_CONTROL from the stack),
//            /middleway/state (for the summary)
// Parameters (private): see README.md. On the end of the drive it writes ~summary (JSON) and
// shuts down (the launch file marks it required, so the whole stack stops with it).
#include <curl/curl.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/NavSatFix.h>

#include <can_to_ros/CanFrame.h>
#include <middleway_controller/MiddlewayState.h>
#include <middleway_sim/SimTruth.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <memory>
#include <thread>

#include "middleway_sim/drive_summary.h"
#include "middleway_sim/rds_speed_field.h"
#include "middleway_sim/simulation.h"

namespace ms = middleway_sim;

namespace {

// GET a URL on the loopback feed server (fault injection); returns false on failure.
bool http_get(const std::string& url) {
  CURL* c = curl_easy_init();
  if (!c) return false;
  curl_easy_setopt(c, CURLOPT_URL, url.c_str());
  curl_easy_setopt(c, CURLOPT_TIMEOUT, 2L);
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, +[](char*, size_t s, size_t n, void*) { return s * n; });
  const CURLcode rc = curl_easy_perform(c);
  long code = 0;
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &code);
  curl_easy_cleanup(c);
  return rc == CURLE_OK && code == 200;
}

class SimNode {
 public:
  SimNode() : pnh_("~") {}

  int run() {
    std::string rds_path, leader_path, mm_path, gantries_path, schedule_path, driver, events;
    pnh_.param<std::string>("rds", rds_path, "");
    pnh_.param<std::string>("leader", leader_path, "");
    pnh_.param<std::string>("mm_locations", mm_path, "");
    pnh_.param<std::string>("gantries", gantries_path, "");
    pnh_.param<std::string>("schedule", schedule_path, "");
    pnh_.param<std::string>("driver", driver, "1:mode=normal,1:set=75,5:engage");
    pnh_.param<std::string>("events", events, "");
    pnh_.param<std::string>("summary", summary_path_, "");
    pnh_.param<std::string>("feed_control_url", feed_control_url_, "");
    pnh_.param("duration_s", duration_s_, 0.0);
    pnh_.param("time_factor", time_factor_, 10.0);
    pnh_.param("truth_rate_hz", truth_rate_hz_, 20.0);
    pnh_.param("progress_period_s", progress_period_s_, 30.0);
    pnh_.param("wait_for_stack_s", wait_for_stack_s_, 60.0);
    pnh_.param("wait_for_controller", wait_for_controller_, true);
    pnh_.param("max_stack_lag_s", max_stack_lag_s_, 0.1);

    ms::SimConfig cfg;
    pnh_.param("start_mm", cfg.start_mm, cfg.start_mm);
    pnh_.param("end_mm", cfg.end_mm, cfg.end_mm);
    pnh_.param("ego_lane", cfg.ego_lane, cfg.ego_lane);
    pnh_.param("initial_speed_mps", cfg.initial_speed_mps, cfg.initial_speed_mps);
    pnh_.param("start_offset_s", cfg.field_t0_s, cfg.field_t0_s);
    pnh_.param("gps_noise_m", cfg.gps_noise_m, cfg.gps_noise_m);
    pnh_.param("traffic", cfg.traffic, true);
    pnh_.param("leader_gap_m", cfg.traffic_params.scripted_leader_gap_m, cfg.traffic_params.scripted_leader_gap_m);
    pnh_.param("radar_dropout_probability", cfg.radar.dropout_probability, cfg.radar.dropout_probability);
    pnh_.param("radar_long_noise_m", cfg.radar.long_noise_m, cfg.radar.long_noise_m);
    pnh_.param("radar_speed_noise_mps", cfg.radar.speed_noise_mps, cfg.radar.speed_noise_mps);
    int seed = 1;
    pnh_.param("seed", seed, 1);
    cfg.traffic_params.seed = unsigned(seed);
    cfg.radar.seed = unsigned(seed) + 6;

    try {
      cfg.driver = ms::parse_driver_script(driver);
      cfg.events = ms::parse_events(events);
      if (!rds_path.empty()) field_ = std::make_unique<ms::RdsSpeedField>(ms::RdsSpeedField::load(rds_path));
      if (cfg.traffic && !field_) throw std::runtime_error("traffic needs ~rds");
      if (!leader_path.empty()) leader_ = std::make_unique<ms::LeaderProfile>(ms::LeaderProfile::load(leader_path));
      if (!mm_path.empty()) line_ = std::make_unique<ms::MileMarkerLine>(ms::MileMarkerLine::from_csv_file(mm_path));
      std::vector<ms::Gantry> gantries;
      if (!gantries_path.empty()) gantries = ms::load_westbound_gantries(gantries_path);
      std::vector<ms::VslChange> schedule;
      if (!schedule_path.empty()) schedule = ms::load_vsl_schedule_csv(schedule_path);
      ms::SpeedField f;
      if (field_) {
        const ms::RdsSpeedField* fp = field_.get();
        f = [fp](double mm, double t, int lane) { return fp->speed_mps(mm, t, lane); };
      }
      // ROS time = epoch + field time: the real morning's unix time with RDS data (so bags carry
      // the real clock), else ms::kNoFieldEpochS. The schedule's time_s is ROS time.
      const double epoch = field_ ? field_->start_unix_s() : ms::kNoFieldEpochS;
      clock0_s_ = epoch + cfg.field_t0_s;
      for (auto& c : schedule) c.t_s -= epoch;
      sim_ = std::make_unique<ms::Simulation>(cfg, f, leader_.get(), line_.get(), gantries, schedule);
    } catch (const std::exception& e) {
      ROS_FATAL("middleway_sim: %s", e.what());
      return 2;
    }
    cfg_ = cfg;
    if (!summary_path_.empty()) std::remove(summary_path_.c_str());  // a stale one must not pass for this drive
    for (const auto& e : cfg.events)
      if (e.name == "feed_outage" && feed_control_url_.empty())
        ROS_WARN("middleway_sim: feed_outage event without ~feed_control_url: the feed is not faulted");

    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    frames_pub_ = nh_.advertise<can_to_ros::CanFrame>("/sim/can/frames", 2000);
    gps_pub_ = nh_.advertise<sensor_msgs::NavSatFix>("/gps/fix", 20);
    truth_pub_ = nh_.advertise<middleway_sim::SimTruth>("/sim/truth", 50);
    tx_sub_ = nh_.subscribe("/car/can/tx", 200, &SimNode::on_tx, this, ros::TransportHints().tcpNoDelay());
    state_sub_ = nh_.subscribe("/middleway/state", 200, &SimNode::on_state, this, ros::TransportHints().tcpNoDelay());

    publish_clock(0.0);
    if (!wait_for_stack()) return 3;
    loop();
    return finish();
  }

 private:
  void publish_clock(double t_s) {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(clock0_s_ + t_s);
    clock_pub_.publish(c);
  }
  ros::Time stamp(double t_s) const { return ros::Time(clock0_s_ + t_s); }

  bool wait_for_stack() {
    // The stack must be up before the drive starts: the receiver reading the bus, the ACC_CONTROL
    // sender and the controller connected. /clock holds at t=0 meanwhile (the sender's and the
    // controller's timers run on it, so a tick cannot be waited for).
    const auto t0 = std::chrono::steady_clock::now();
    while (ros::ok()) {
      publish_clock(0.0);
      ros::spinOnce();
      if (frames_pub_.getNumSubscribers() > 0 && tx_sub_.getNumPublishers() > 0 &&
          (state_sub_.getNumPublishers() > 0 || !wait_for_controller_)) break;
      const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (waited > wait_for_stack_s_) {
        ROS_FATAL("middleway_sim: after %.0f s the stack is not up: /sim/can/frames readers %u, /car/can/tx "
                  "publishers %u, /middleway/state publishers %u (can_to_ros receiver source:=topic, sender "
                  "sink:=topic, middleway_controller)",
                  waited, frames_pub_.getNumSubscribers(), tx_sub_.getNumPublishers(), state_sub_.getNumPublishers());
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // subscriptions settle
    return ros::ok();
  }

  void on_tx(const can_to_ros::CanFrame::ConstPtr& m) {
    can_to_ros::Frame f;
    f.id = m->id;
    f.is_extended = m->is_extended;
    f.dlc = m->dlc;
    for (size_t i = 0; i < m->data.size() && i < f.data.size(); ++i) f.data[i] = m->data[i];
    if (!sim_->on_can_frame(f) && bad_logged_++ < 5) ROS_WARN("middleway_sim: undecodable ACC_CONTROL frame");
  }

  void on_state(const middleway_controller::MiddlewayState::ConstPtr& m) {
    ms::ControllerSample c;
    c.t_s = m->header.stamp.toSec() - clock0_s_;
    c.engaged = m->engaged;
    c.mode = m->mode;
    c.v_ego_mps = m->v_ego_mps;
    c.v_pr_valid = m->v_pr_valid;
    c.v_pr_mps = m->v_pr_mps;
    c.vsl_valid = m->vsl_valid;
    c.v_vsl_mps = m->v_vsl_mps;
    c.hold_back = m->hold_back;
    summary_.add_controller(c);
    last_mode_ = m->mode_name;
    last_state_t_s_ = std::max(last_state_t_s_, m->header.stamp.toSec() - clock0_s_);
    ++states_;
  }

  void feed_fault(const char* fault) {
    const std::string url = feed_control_url_ + "?fault=" + fault;
    if (!http_get(url)) ROS_WARN("middleway_sim: feed fault request failed: %s", url.c_str());
    else ROS_INFO("middleway_sim: feed fault -> %s", fault);
  }

  void loop() {
    const double dt = cfg_.dt_s;
    const auto wall0 = std::chrono::steady_clock::now();
    double next_truth = 0.0, next_progress = progress_period_s_;
    bool feed_faulted = false, was_collision = false;
    while (ros::ok()) {
      const double t = sim_->t_s();
      if (duration_s_ > 0 && t >= duration_s_) { end_reason_ = "duration"; break; }
      if (sim_->finished()) { end_reason_ = "end of the road"; break; }
      // Pace: sim time may run at most time_factor x the wall clock.
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (time_factor_ > 0 && t > wall * time_factor_) {
        std::this_thread::sleep_for(std::chrono::microseconds(int64_t(1e6 * (t / time_factor_ - wall))));
      }
      ros::spinOnce();
      // Never run ahead of the stack by more than max_stack_lag_s of simulated time (the
      // controller's newest /middleway/state): results then do not depend on the machine's load.
      if (max_stack_lag_s_ > 0 && states_ > 0) {
        const auto lag0 = std::chrono::steady_clock::now();
        while (ros::ok() && t - last_state_t_s_ > max_stack_lag_s_ &&
               std::chrono::steady_clock::now() - lag0 < std::chrono::seconds(2)) {
          std::this_thread::sleep_for(std::chrono::microseconds(200));
          ros::spinOnce();
        }
      }
      if (!feed_control_url_.empty()) {
        const bool outage = sim_->event_active("feed_outage");
        if (outage != feed_faulted) { feed_fault(outage ? "http500" : "none"); feed_faulted = outage; }
      }
      const ms::StepOutput out = sim_->step();
      publish_clock(sim_->t_s());
      for (const auto& f : out.frames) {
        can_to_ros::CanFrame m;
        m.header.stamp = stamp(f.stamp_s);
        m.bus = f.bus;
        m.id = f.id;
        m.is_extended = f.is_extended;
        m.dlc = f.dlc;
        m.data.assign(f.data.begin(), f.data.begin() + f.dlc);
        frames_pub_.publish(m);
      }
      if (out.gps && out.gps->valid) {
        sensor_msgs::NavSatFix fix;
        fix.header.stamp = stamp(out.gps->t_s);
        fix.header.frame_id = "gps";
        fix.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
        fix.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
        fix.latitude = out.gps->position.latitude_deg;
        fix.longitude = out.gps->position.longitude_deg;
        fix.altitude = 180.0;
        const double var = std::max(1.0, cfg_.gps_noise_m * cfg_.gps_noise_m);
        fix.position_covariance = {var, 0, 0, 0, var, 0, 0, 0, 4 * var};
        fix.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
        gps_pub_.publish(fix);
      }
      const ms::Truth& tr = out.truth;
      summary_.add_truth(tr.t_s, dt, tr.cruise_engaged, tr.ego_speed_mps, tr.ego_accel_mps2, tr.lead_present,
                         tr.gap_m, tr.collision && !was_collision, tr.posted_limit_mph);
      if (tr.collision && !was_collision)
        ROS_ERROR("middleway_sim: COLLISION at t=%.2f s, mm %.3f, ego %.1f m/s, lead %.1f m/s", tr.t_s,
                  tr.ego_mile_marker, tr.ego_speed_mps, tr.lead_speed_mps);
      was_collision = tr.collision;
      if (tr.t_s >= next_truth - 1e-9) {
        next_truth += 1.0 / truth_rate_hz_;
        publish_truth(tr);
      }
      if (tr.t_s >= next_progress) {
        next_progress += progress_period_s_;
        const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        ROS_INFO("middleway_sim: t=%6.0f s%s  MM %.2f  ego %4.1f m/s  gap %5.1f m  posted %s mph  mode %s  (%.1fx real time)",
                 tr.t_s, duration_s_ > 0 ? ("/" + std::to_string(int(duration_s_))).c_str() : "", tr.ego_mile_marker,
                 tr.ego_speed_mps, std::isfinite(tr.gap_m) ? tr.gap_m : -1.0,
                 std::isfinite(tr.posted_limit_mph) ? std::to_string(int(tr.posted_limit_mph)).c_str() : "-",
                 last_mode_.empty() ? "-" : last_mode_.c_str(), tr.t_s / std::max(w, 1e-3));
      }
    }
    if (feed_faulted) feed_fault("none");
  }

  void publish_truth(const ms::Truth& tr) {
    middleway_sim::SimTruth m;
    m.header.stamp = stamp(tr.t_s);
    m.sim_time_s = tr.t_s;
    m.ego_position_m = tr.ego_position_m;
    m.ego_mile_marker = tr.ego_mile_marker;
    m.ego_speed_mps = tr.ego_speed_mps;
    m.ego_accel_mps2 = tr.ego_accel_mps2;
    m.accel_request_mps2 = tr.accel_request_mps2;
    m.cruise_engaged = tr.cruise_engaged;
    m.lead_present = tr.lead_present;
    m.lead_id = tr.lead_id;
    m.gap_m = tr.gap_m;
    m.lead_speed_mps = tr.lead_speed_mps;
    m.time_headway_s = tr.time_headway_s;
    m.collision = tr.collision;
    m.collisions = tr.collisions;
    m.posted_limit_mph = tr.posted_limit_mph;
    m.field_speed_mps = tr.field_speed_mps;
    m.events = tr.events;
    truth_pub_.publish(m);
  }

  int finish() {
    nlohmann::json j = summary_.to_json();
    ROS_INFO("middleway_sim: drive ended (%s) at t=%.1f s; %llu ACC_CONTROL frames, %llu bad, %llu controller states",
             end_reason_.c_str(), sim_->t_s(), (unsigned long long)sim_->commands(),
             (unsigned long long)sim_->bad_commands(), (unsigned long long)states_);
    if (!summary_path_.empty()) {
      std::ofstream out(summary_path_);
      out << j.dump(2) << "\n";
      if (!out) {
        ROS_FATAL("middleway_sim: cannot write %s", summary_path_.c_str());
        return 4;
      }
    }
    return end_reason_.empty() ? 5 : 0;
  }

  ros::NodeHandle nh_, pnh_;
  ros::Publisher clock_pub_, frames_pub_, gps_pub_, truth_pub_;
  ros::Subscriber tx_sub_, state_sub_;
  std::unique_ptr<ms::RdsSpeedField> field_;
  std::unique_ptr<ms::LeaderProfile> leader_;
  std::unique_ptr<ms::MileMarkerLine> line_;
  std::unique_ptr<ms::Simulation> sim_;
  ms::SimConfig cfg_;
  ms::DriveSummary summary_{middleway_controller::MiddlewayState::PAPER_RULE_TOLERANCE_MPS};
  std::string summary_path_, feed_control_url_, end_reason_, last_mode_;
  double duration_s_ = 0, time_factor_ = 10, truth_rate_hz_ = 20, progress_period_s_ = 30, wait_for_stack_s_ = 30;
  double clock0_s_ = 0, last_state_t_s_ = 0, max_stack_lag_s_ = 0.1;
  bool wait_for_controller_ = true;
  int bad_logged_ = 0;
  uint64_t states_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "middleway_sim");
  curl_global_init(CURL_GLOBAL_DEFAULT);
  SimNode node;
  const int rc = node.run();
  curl_global_cleanup();
  ros::shutdown();
  return rc;
}
