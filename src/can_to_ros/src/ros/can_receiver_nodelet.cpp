// CanReceiverNodelet: frames from a log, the simulator's topic (or SocketCAN) -> typed topics.
//   ~source         candump | csv | topic (| socketcan)       [candump]
//   ~file           log file for candump / csv
//   ~rate           replay rate: 1 real time, N times faster, 0 as fast as possible   [1.0]
//   ~publish_clock  publish /clock from the log stamps (run consumers with use_sim_time)  [false]
//   ~clock_period   log seconds between /clock messages                  [0.005]
//   ~frame_topic    CanFrame topic of source "topic"                    [/sim/can/frames]
//   ~interface      SocketCAN interface(s) of source "socketcan"         [can0]
//   ~socketcan_id_filter  kernel id filter: none | topics | 0xB4,0x1D2,...  [none]
//   ~powertrain_bus, ~radar_bus  buses to read (-1 any)                 [0, 1]
//   ~frame_id, ~radar_frame_id  header frame ids                         [base_link, radar]
//   ~legacy_topics  also publish the deployment's topic names (README)  [false]
//   ~start_delay    wall seconds to wait before a log replay starts (subscribers connect)  [0]
// Publishes car/state, car/cruise, car/lead, car/radar/tracks, car/can/rx (+ /diagnostics).
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>

#include "can_to_ros/frame_source_factory.h"
#include "can_to_ros/log_sources.h"
#include "can_to_ros/queue_source.h"
#ifdef CAN_TO_ROS_HAVE_SOCKETCAN
#include "can_to_ros/socketcan_source.h"
#endif
#include "can_to_ros/replay_pacer.h"
#include "can_to_ros/ros_conversions.h"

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
    FrameSourceParams sp;
    pnh.param<std::string>("source", sp.source, "candump");
    pnh.param<std::string>("file", sp.file, "");
    pnh.param<std::string>("interface", sp.interface, "can0");
    pnh.param<std::string>("socketcan_id_filter", sp.socketcan_id_filter, "none");
    pnh.param("rate", rate_, 1.0);
    pnh.param("publish_clock", publish_clock_, false);
    pnh.param("clock_period", clock_period_s_, 0.005);
    pnh.param<std::string>("frame_id", frame_id_, "base_link");
    pnh.param<std::string>("radar_frame_id", radar_frame_id_, "radar");
    pnh.param("legacy_topics", legacy_, false);
    pnh.param("start_delay", start_delay_s_, 0.0);
    VehicleStateAssembler::Config cfg;
    pnh.param("powertrain_bus", cfg.powertrain_bus, 0);
    pnh.param("radar_bus", cfg.radar_bus, 1);
    assembler_ = VehicleStateAssembler(cfg);
    is_log_ = sp.source == "candump" || sp.source == "csv";
    if (is_log_ && sp.file.empty()) {
      NODELET_FATAL("can_to_ros: source '%s' needs the ~file parameter", sp.source.c_str());
      throw std::runtime_error("can_to_ros: no ~file");  // the loader then unloads the nodelet
    }
    std::string error;
    source_ = makeFrameSource(sp, &error);
    if (!source_) {
      NODELET_FATAL("can_to_ros: %s", error.c_str());
      throw std::runtime_error("can_to_ros: " + error);
    }
    pub_state_ = nh.advertise<VehicleState>("car/state", 20);
    pub_cruise_ = nh.advertise<CruiseState>("car/cruise", 20);
    pub_lead_ = nh.advertise<LeadVehicle>("car/lead", 20);
    pub_tracks_ = nh.advertise<RadarTracks>("car/radar/tracks", 20);
    pub_rx_ = nh.advertise<CanFrame>("car/can/rx", 2000);
    if (publish_clock_) pub_clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1000);
    if (legacy_) {
      pub_vel_x_ = nh.advertise<std_msgs::Float64>("car/state/vel_x", 20);
      pub_sport_ = nh.advertise<std_msgs::Bool>("car/state/sport_mode", 5);
      pub_eco_ = nh.advertise<std_msgs::Bool>("car/state/eco_mode", 5);
      pub_set_speed_ = nh.advertise<std_msgs::Float64>("acc/set_speed", 20);
      for (int i = 0; i < kRadarTracks; ++i)
        pub_track_a_[i] = nh.advertise<geometry_msgs::PointStamped>("car/radar/track_a" + std::to_string(i), 20);
    }
    if (sp.source == "topic") {
      std::string topic;
      pnh.param<std::string>("frame_topic", topic, "/sim/can/frames");
      queue_ = static_cast<QueueFrameSource*>(source_.get());
      sub_frames_ = nh.subscribe<CanFrame>(topic, 2000, [this](const CanFrame::ConstPtr& m) {
        queue_->push(fromMsg(*m));
      });
    }
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID(source_->describe());
    updater_->add("CAN receive", this, &CanReceiverNodelet::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex_);
      updater_->force_update();
    });
    NODELET_INFO("can_to_ros: reading %s (rate %g%s)", source_->describe().c_str(), rate_,
                 publish_clock_ ? ", publishing /clock" : "");
    running_ = true;
    reader_ = std::thread([this] { readLoop(); });
  }

  void readLoop() {
    if (is_log_ && start_delay_s_ > 0) ros::WallDuration(start_delay_s_).sleep();
    ReplayPacer pacer(is_log_ ? rate_ : 0.0);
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
        break;
      }
      if (is_log_) {
        const double now_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        double delay_s = pacer.delayFor(f.stamp_s, now_s);
        while (delay_s > 0 && running_ && ros::ok()) {  // in slices, so shutdown is never held up by a gap
          const double slice_s = delay_s < 0.1 ? delay_s : 0.1;
          std::this_thread::sleep_for(std::chrono::duration<double>(slice_s));
          delay_s -= slice_s;
        }
        if (!running_) break;
      }
      handle(f);
    }
  }

  void handle(const Frame& f) {
    uint32_t publish;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      publish = assembler_.onFrame(f);
    }
    // /clock at most every clock_period_s of log time (like rosbag play's --hz), and whenever time
    // goes backwards
    if (publish_clock_ && (f.stamp_s >= last_clock_s_ + clock_period_s_ || f.stamp_s < last_clock_s_)) {
      rosgraph_msgs::Clock c;
      c.clock = toRosTime(f.stamp_s);
      pub_clock_.publish(c);
      last_clock_s_ = f.stamp_s;
    }
    pub_rx_.publish(toMsg(f));
    namespace t = dbc::topics;
    if (publish & t::kVehicleState) {
      const VehicleStateData& v = assembler_.vehicleState();
      pub_state_.publish(toMsg(v, frame_id_));
      if (legacy_) {
        std_msgs::Float64 vel;
        vel.data = v.speed_mps;
        pub_vel_x_.publish(vel);
        std_msgs::Bool b;
        b.data = v.drive_mode == DriveMode::kSport;
        pub_sport_.publish(b);
        b.data = v.drive_mode == DriveMode::kEco;
        pub_eco_.publish(b);
      }
    }
    if (publish & t::kCruise) {
      pub_cruise_.publish(toMsg(assembler_.cruiseState(), frame_id_));
      if (legacy_) {
        std_msgs::Float64 s;
        s.data = assembler_.cruiseState().set_speed_mps;
        pub_set_speed_.publish(s);
      }
    }
    if (publish & t::kLead) pub_lead_.publish(toMsg(assembler_.leadVehicle(), frame_id_));
    if (publish & t::kRadarTracks) {
      const RadarCycleData& c = assembler_.radarCycle();
      pub_tracks_.publish(toMsg(c, radar_frame_id_));
      if (legacy_) {
        for (const RadarTrackData& tr : c.tracks) {
          geometry_msgs::PointStamped p;
          p.header.stamp = toRosTime(c.stamp_s);
          p.header.frame_id = radar_frame_id_;
          p.point.x = tr.long_dist_m;
          p.point.y = tr.lat_dist_m;
          p.point.z = tr.rel_speed_mps;
          pub_track_a_[tr.index].publish(p);
        }
      }
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const RxCounters& c = assembler_.counters();
    uint64_t bad_lines = 0;
    if (auto* log = dynamic_cast<LogFrameSource*>(source_.get())) bad_lines = log->counters().bad_lines;
    const uint64_t dropped = queue_ ? queue_->dropped() : 0;
    const uint64_t bad = c.bad_length + c.bad_checksum + bad_lines;
    if (bad > 0) stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%llu bad frames or log lines",
                               (unsigned long long)bad);
    else if (ended_) stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "log ended");
    else stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "receiving");
    stat.add("source", source_->describe());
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

  std::unique_ptr<FrameSource> source_;
  QueueFrameSource* queue_ = nullptr;
  VehicleStateAssembler assembler_;
  std::mutex mutex_;
  std::thread reader_;
  std::atomic<bool> running_{false};
  bool ended_ = false, is_log_ = false, publish_clock_ = false, legacy_ = false;
  double rate_ = 1.0, start_delay_s_ = 0.0, clock_period_s_ = 0.005, last_clock_s_ = -1e300;
  std::string frame_id_, radar_frame_id_;
  ros::Publisher pub_state_, pub_cruise_, pub_lead_, pub_tracks_, pub_rx_, pub_clock_;
  ros::Publisher pub_vel_x_, pub_sport_, pub_eco_, pub_set_speed_, pub_track_a_[kRadarTracks];
  ros::Subscriber sub_frames_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diag_timer_;
};

}  // namespace can_to_ros

PLUGINLIB_EXPORT_CLASS(can_to_ros::CanReceiverNodelet, nodelet::Nodelet)
