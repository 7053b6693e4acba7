// CanReceiverNodelet: frames from a log, the simulator's topic (or SocketCAN) -> typed topics.
// Parameters (defaults and ranges: ReceiverConfig, core/receiver_config.h; a bad value refuses
// the start): ~source candump|csv|topic|socketcan, ~file, ~rate, ~publish_clock,
// ~clock_period_s, ~start_delay_s, ~rx_timeout_s, ~frame_topic, ~interface, ~socketcan_id_filter,
// ~powertrain_bus, ~radar_bus, ~frame_id, ~radar_frame_id, ~legacy_topics.
// Publishes car/state, car/cruise, car/lead, car/radar/tracks, car/can/rx (+ /diagnostics);
// the per-frame path is receiveFrame() (ros/receive_path.h), which socketcan_bench measures.
// Diagnostics run on ROS time (sim time in the simulator and in a replay on /clock), every
// ~diagnostic_period (diagnostic_updater's, 1 s), so the counters, the frame rate and the
// silence timeout read the same at any replay or simulation speed.
#include <algorithm>
#include <atomic>
#include <limits>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>

#include <middleway_common/ros_params.h>

#include "can_to_ros/core/frame_source_factory.h"
#include "can_to_ros/core/log_sources.h"
#include "can_to_ros/core/queue_source.h"
#ifdef CAN_TO_ROS_HAVE_SOCKETCAN
#include "can_to_ros/core/socketcan_source.h"
#endif
#include "can_to_ros/core/receiver_config.h"
#include "can_to_ros/core/replay_pacer.h"
#include "can_to_ros/core/rx_activity.h"
#include "can_to_ros/ros/receive_path.h"
#include "can_to_ros/ros/ros_conversions.h"

namespace can_to_ros {

class CanReceiverNodelet : public nodelet::Nodelet {
 public:
  ~CanReceiverNodelet() override {
    running_ = false;
    if (queue_) queue_->close();
    if (reader_.joinable()) reader_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // Defaults live in ReceiverConfig only; parameters override them and are validated at once.
    middleway::ParamReader reader(pnh);
    reader.get("source", cfg_.source.source);
    reader.get("file", cfg_.source.file);
    reader.get("interface", cfg_.source.interface);
    reader.get("socketcan_id_filter", cfg_.source.socketcan_id_filter);
    reader.get("frame_topic", cfg_.frame_topic);
    reader.get("rate", cfg_.rate);
    reader.get("publish_clock", cfg_.publish_clock);
    reader.get("clock_period_s", cfg_.clock_period_s);
    reader.get("start_delay_s", cfg_.start_delay_s);
    reader.get("rx_timeout_s", cfg_.rx_timeout_s);
    reader.get("frame_id", cfg_.ids.frame_id);
    reader.get("radar_frame_id", cfg_.ids.radar_frame_id);
    reader.get("legacy_topics", cfg_.legacy_topics);
    reader.get("powertrain_bus", cfg_.assembler.powertrain_bus);
    reader.get("radar_bus", cfg_.assembler.radar_bus);
    reader.declare("diagnostic_period");  // diagnostic_updater's
    reader.warnUnknown();
    if (!middleway::acceptOrFailStart(getName(), reader, cfg_.validate())) return;
    assembler_ = VehicleStateAssembler(cfg_.assembler);
    activity_ = std::make_unique<RxActivity>(cfg_.rx_timeout_s);
    is_log_ = cfg_.source.source == "candump" || cfg_.source.source == "csv";
    std::string error;
    source_ = makeFrameSource(cfg_.source, &error);
    if (!source_) {
      middleway::failStart(getName() + ": " + error);
      return;
    }
    out_.pub_state = nh.advertise<VehicleState>("car/state", 20);
    out_.pub_cruise = nh.advertise<CruiseState>("car/cruise", 20);
    out_.pub_lead = nh.advertise<LeadVehicle>("car/lead", 20);
    out_.pub_tracks = nh.advertise<RadarTracks>("car/radar/tracks", 20);
    out_.pub_rx = nh.advertise<CanFrame>("car/can/rx", 2000);
    if (cfg_.publish_clock) pub_clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1000);
    out_.legacy = cfg_.legacy_topics;
    if (cfg_.legacy_topics) {
      out_.pub_vel_x = nh.advertise<std_msgs::Float64>("car/state/vel_x", 20);
      out_.pub_sport = nh.advertise<std_msgs::Bool>("car/state/sport_mode", 5);
      out_.pub_eco = nh.advertise<std_msgs::Bool>("car/state/eco_mode", 5);
      out_.pub_set_speed = nh.advertise<std_msgs::Float64>("acc/set_speed", 20);
      for (int i = 0; i < kRadarTracks; ++i)
        out_.pub_track_a[i] = nh.advertise<geometry_msgs::PointStamped>("car/radar/track_a" + std::to_string(i), 20);
    }
    if (cfg_.source.source == "topic") {
      queue_ = static_cast<QueueFrameSource*>(source_.get());
      sub_frames_ = nh.subscribe<CanFrame>(cfg_.frame_topic, 2000, [this](const CanFrame::ConstPtr& m) {
        queue_->push(fromMsg(*m));
      });
    }
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID(source_->describe());
    updater_->add("CAN receive", this, &CanReceiverNodelet::diagnose);
    // ROS time, not wall time: at 20x real time a 1 s wall timer is 20 simulated seconds.
    // force_update, not update(): update() skips a tick that comes a little early, which
    // doubles the period now and then.
    diag_timer_ = nh.createTimer(ros::Duration(updater_->getPeriod()), [this](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      updater_->force_update();
    });
    NODELET_INFO("can_to_ros: reading %s (rate %g%s)", source_->describe().c_str(), cfg_.rate,
                 cfg_.publish_clock ? ", publishing /clock" : "");
    running_ = true;
    reader_ = std::thread([this] { readLoop(); });
  }

  void readLoop() {
    if (is_log_ && cfg_.start_delay_s > 0) ros::WallDuration(cfg_.start_delay_s).sleep();
    ReplayPacer pacer(is_log_ ? cfg_.rate : 0.0);
    const auto wall0 = std::chrono::steady_clock::now();
    Frame f;
    while (running_ && ros::ok()) {
      const ReadStatus st = source_->read(&f, 0.1);
      if (st == ReadStatus::kTimeout) continue;
      if (st == ReadStatus::kEnd || st == ReadStatus::kError) {
        std::lock_guard<std::mutex> lock(mutex_);
        ended_ = true;
        NODELET_INFO("can_to_ros: %s %s after %llu frames", source_->describe().c_str(),
                     st == ReadStatus::kEnd ? "ended" : "failed", (unsigned long long)assembler_.counters().frames);
        updater_->force_update();  // on sim time the clock stops with the log: say so now
        break;
      }
      if (is_log_) {
        const auto wall_s = [&wall0] {
          return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        };
        const double now_s = wall_s();
        const double due_s = now_s + pacer.delayFor(f.stamp_s, now_s);
        // In slices, so shutdown is never held up by a gap; /clock runs on through a gap in the
        // log (as rosbag play's), so timers on sim time and the silence timeout see it. The
        // clock follows the wall time actually slept (sleeps overshoot), so the replay does not
        // fall behind and then burst through the log after a gap.
        const double slice_s = std::clamp(cfg_.clock_period_s / pacer.rate(), 0.001, 0.1);
        for (double left_s = due_s - now_s; left_s > 0 && running_ && ros::ok(); left_s = due_s - wall_s()) {
          std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left_s, slice_s)));
          advanceClock(f.stamp_s - std::max(0.0, due_s - wall_s()) * pacer.rate(), false);
        }
        if (!running_) break;
      }
      handle(f);
    }
  }

  // /clock at most every clock_period_s of log time (like rosbag play's --hz), and at a frame
  // whenever time goes backwards
  void advanceClock(double log_s, bool at_frame) {
    if (!cfg_.publish_clock) return;
    if (log_s >= last_clock_s_ + cfg_.clock_period_s || (at_frame && log_s < last_clock_s_)) {
      rosgraph_msgs::Clock c;
      c.clock = toRosTime(log_s);
      pub_clock_.publish(c);
      last_clock_s_ = log_s;
    }
  }

  void handle(const Frame& f) {
    advanceClock(f.stamp_s, true);
    const ros::Time now = ros::Time::now();
    const double now_s = now.isZero() ? f.stamp_s : now.toSec();  // zero: on sim time before the first /clock
    receiveFrame(f, assembler_, mutex_, cfg_.ids, out_, [&] { activity_->onFrame(now_s); });
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const RxCounters& c = assembler_.counters();
    uint64_t bad_lines = 0;
    if (auto* log = dynamic_cast<LogFrameSource*>(source_.get())) bad_lines = log->counters().bad_lines;
    const uint64_t dropped = queue_ ? queue_->dropped() : 0;
    const uint64_t bad = c.bad_length + c.bad_checksum + bad_lines;
    const RxActivityReport a = activity_->report(ros::Time::now().toSec());
    if (a.timed_out && !ended_)  // a silent bus first: the bad-frame warning stays once set
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%s for %.1f s", a.any_frame ? "no frames" : "no frame yet",
                    a.silent_s);
    else if (bad > 0) stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%llu bad frames or log lines",
                                    (unsigned long long)bad);
    else if (ended_) stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "log ended");
    else stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "receiving");
    stat.add("source", source_->describe());
    // NaN until two updates have passed (the rate is measured between updates)
    stat.add("frame_rate_hz", a.have_rate ? a.rate_hz : std::numeric_limits<double>::quiet_NaN());
    stat.add("silent_s", a.silent_s);
    stat.add("rx_timeout_s", cfg_.rx_timeout_s);
    stat.add("frames", c.frames);
    stat.add("decoded", c.decoded);
    stat.add("bad_length", c.bad_length);
    stat.add("bad_checksum", c.bad_checksum);
    stat.add("unknown_id", c.unknown_id);
    stat.add("other_bus", c.other_bus);
    stat.add("error_frames", c.error_frames);
    stat.add("bad_log_lines", bad_lines);
    stat.add("radar_cycles", c.radar_cycles);
    stat.add("queue_dropped", dropped);
#ifdef CAN_TO_ROS_HAVE_SOCKETCAN
    // SocketCAN: per-interface status and counters; a bus not receiving is an error.
    std::vector<std::pair<std::string, std::string>> bus_values;
    std::string bus_problem;
    if (socketCanDiagnostics(source_.get(), &bus_values, &bus_problem)) {
      for (const auto& kv : bus_values) stat.add(kv.first, kv.second);
      if (!bus_problem.empty()) stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, bus_problem);
    }
#endif
  }

  // The receiver's publishers, as receiveFrame() (ros/receive_path.h) hands it the messages.
  struct Publishers {
    ros::Publisher pub_state, pub_cruise, pub_lead, pub_tracks, pub_rx;
    ros::Publisher pub_vel_x, pub_sport, pub_eco, pub_set_speed, pub_track_a[kRadarTracks];
    bool legacy = false;
    bool wantsRaw() const { return pub_rx.getNumSubscribers() > 0; }
    void raw(const CanFrame& m) { pub_rx.publish(m); }
    void state(const VehicleState& m, const VehicleStateData& v) {
      pub_state.publish(m);
      if (!legacy) return;
      std_msgs::Float64 vel;
      vel.data = v.speed_mps;
      pub_vel_x.publish(vel);
      std_msgs::Bool b;
      b.data = v.drive_mode == DriveMode::kSport;
      pub_sport.publish(b);
      b.data = v.drive_mode == DriveMode::kEco;
      pub_eco.publish(b);
    }
    void cruise(const CruiseState& m, const CruiseStateData& c) {
      pub_cruise.publish(m);
      if (!legacy) return;
      std_msgs::Float64 s;
      s.data = c.set_speed_mps;
      pub_set_speed.publish(s);
    }
    void lead(const LeadVehicle& m) { pub_lead.publish(m); }
    void tracks(const RadarTracks& m, const RadarCycleData& c) {
      pub_tracks.publish(m);
      if (!legacy) return;
      for (const RadarTrackData& tr : c.tracks) {
        geometry_msgs::PointStamped p;
        p.header.stamp = toRosTime(c.stamp_s);
        p.header.frame_id = m.header.frame_id;
        p.point.x = tr.long_dist_m;
        p.point.y = tr.lat_dist_m;
        p.point.z = tr.rel_speed_mps;
        pub_track_a[tr.index].publish(p);
      }
    }
  };

  ReceiverConfig cfg_;
  Publishers out_;
  std::unique_ptr<FrameSource> source_;
  QueueFrameSource* queue_ = nullptr;
  VehicleStateAssembler assembler_;
  std::unique_ptr<RxActivity> activity_;  // guarded by mutex_
  std::mutex mutex_;
  std::thread reader_;
  std::atomic<bool> running_{false};
  bool ended_ = false, is_log_ = false;
  double last_clock_s_ = -1e300;
  ros::Publisher pub_clock_;
  ros::Subscriber sub_frames_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::Timer diag_timer_;
};

}  // namespace can_to_ros

PLUGINLIB_EXPORT_CLASS(can_to_ros::CanReceiverNodelet, nodelet::Nodelet)
