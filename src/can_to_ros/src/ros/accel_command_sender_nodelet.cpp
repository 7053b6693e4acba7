// can_to_ros/AccelCommandSenderNodelet: the controller's acceleration command to ACC_CONTROL.
//
// Subscribes car/cruise/accel_cmd (AccelCommand) and car/cruise (CruiseState); a timer at
// ~rate_hz (30) on ROS time (sim time in the simulator) runs the AccelCommandGate and sends one
// ACC_CONTROL frame per tick through the transmit allow-list to the sink:
//   ~sink = socketcan: a raw socket on ~iface (can0); each frame sent is also published
//           on car/can/tx for recording.
//   ~sink = topic:     frames are published on car/can/tx only (the simulator's bus).
// ~read_only transmits nothing. A command with fcw=true sounds the cluster's chime (ACC_HUD).
// Every parameter is validated at start; a bad one refuses the start. Every tick's decision is
// on /diagnostics.
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <middleway_common/ros_params.h>
#include <middleway_common/topic_watch.h>

#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "can_to_ros/AccelCommand.h"
#include "can_to_ros/CanFrame.h"
#include "can_to_ros/CruiseState.h"
#include "can_to_ros/core/accel_command.h"
#include "can_to_ros/ros/ros_conversions.h"
#include "can_to_ros/core/socketcan.h"

namespace can_to_ros {

namespace {

// The simulator's bus: every frame becomes a CanFrame message.
class TopicSink : public FrameSink {
 public:
  explicit TopicSink(ros::Publisher* pub) : pub_(pub) {}
  bool send(const Frame& frame) override {
    pub_->publish(toMsg(frame));
    return true;
  }
  std::string describe() const override { return "topic:" + pub_->getTopic(); }

 private:
  ros::Publisher* pub_;
};

}  // namespace

class AccelCommandSenderNodelet : public nodelet::Nodelet {
 public:
  ~AccelCommandSenderNodelet() override { timer_.stop(); }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();

    // Defaults live in AccelSenderConfig only; parameters override them, then the whole
    // configuration is validated before anything is opened or advertised.
    AccelSenderConfig cfg;
    middleway::ParamReader reader(pnh);
    reader.get("min_accel_mps2", cfg.gate.min_accel_mps2);
    reader.get("max_accel_mps2", cfg.gate.max_accel_mps2);
    reader.get("max_command_age_s", cfg.gate.max_command_age_s);
    reader.get("max_cruise_age_s", cfg.gate.max_cruise_age_s);
    reader.get("engage_hold_s", cfg.gate.engage_hold_s);
    reader.get("read_only", cfg.gate.read_only);
    reader.get("rate_hz", cfg.rate_hz);
    reader.get("bus", cfg.bus);
    reader.get("sink", cfg.sink);
    reader.get("iface", cfg.iface);
    reader.get("reconnect_max_s", cfg.reconnect_max_s);
    reader.get("allowed_ids", cfg.allowed_ids);
    reader.get("fcw_chime", cfg.fcw_chime);
    reader.get("fcw_repeat_s", cfg.fcw_repeat_s);
    const auto get = [&reader](const char* name, double& field) { reader.get(name, field); };
    middleway::forEachTopicRateParam("accel_cmd", cfg.accel_cmd, get);
    middleway::forEachTopicRateParam("cruise", cfg.cruise, get);
    reader.declare("diagnostic_period");  // diagnostic_updater's
    reader.warnUnknown();
    // A bad value stops the node here: no socket, no publisher, no frame (see README_vehicle_io.md).
    if (!middleway::acceptOrFailStart(getName(), reader, cfg.validate())) return;

    tx_pub_ = nh.advertise<CanFrame>("car/can/tx", 100);
    if (cfg.gate.read_only) {
      // Listen-only: not even a transmit socket is opened.
      NODELET_WARN("read_only: ACC_CONTROL sender transmits nothing");
    } else if (cfg.sink == "socketcan") {
      SocketCanOptions o;
      o.iface = cfg.iface;
      o.reconnect_max_s = cfg.reconnect_max_s;
      o.bus = static_cast<uint8_t>(cfg.bus);
      socketcan_ = std::make_unique<SocketCanSink>(o);
      sink_ = socketcan_.get();
      publish_sent_ = true;
    } else {  // "topic" (validate() allows nothing else)
      topic_sink_ = std::make_unique<TopicSink>(&tx_pub_);
      sink_ = topic_sink_.get();
    }
    sender_ = std::make_unique<AccelCommandSender>(cfg, sink_);

    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID(sink_ ? sink_->describe() : "none");
    updater_->add("ACC_CONTROL sender", this, &AccelCommandSenderNodelet::diagnose);
    cmd_watch_ = std::make_unique<middleway::WatchedTopic>(nh.resolveName("car/cruise/accel_cmd"), *updater_,
                                                           cfg.accel_cmd);
    cruise_watch_ = std::make_unique<middleway::WatchedTopic>(nh.resolveName("car/cruise"), *updater_, cfg.cruise);

    cmd_sub_ = nh.subscribe("car/cruise/accel_cmd", 10, &AccelCommandSenderNodelet::onCommand, this,
                            ros::TransportHints().tcpNoDelay());
    cruise_sub_ = nh.subscribe("car/cruise", 10, &AccelCommandSenderNodelet::onCruise, this,
                               ros::TransportHints().tcpNoDelay());

    timer_ = nh.createTimer(ros::Duration(1.0 / cfg.rate_hz), &AccelCommandSenderNodelet::onTick, this);
    NODELET_INFO("ACC_CONTROL sender: %.1f Hz, %s, %s%s%s", cfg.rate_hz,
                 sender_->allow_list().describe().c_str(),
                 cfg.gate.read_only ? "READ-ONLY (transmitting nothing), " : "", cfg.sink.c_str(),
                 cfg.fcw_chime ? ", FCW chime on ACC_HUD" : "");
  }

  void onCommand(const AccelCommand::ConstPtr& msg) {
    cmd_watch_->tick(msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    sender_->gate().onCommand(msg->header.stamp.toSec(), msg->accel_mps2, msg->fcw);
  }

  void onCruise(const CruiseState::ConstPtr& msg) {
    cruise_watch_->tick(msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    sender_->gate().onCruiseState(msg->header.stamp.toSec(), msg->controls_allowed);
  }

  void onTick(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_ = sender_->tick(now.toSec());
      ++ticks_;
      if (last_.sent && publish_sent_) tx_pub_.publish(toMsg(last_.frame));
      if (last_.hud_sent && publish_sent_) tx_pub_.publish(toMsg(last_.hud_frame));
    }
    updater_->update();
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const AccelCommandGate& g = sender_->gate();
    const GateReason r = last_.decision.reason;
    using diagnostic_msgs::DiagnosticStatus;
    uint8_t level = DiagnosticStatus::OK;
    std::string summary = std::string("last tick: ") + toString(r);
    if (socketcan_ && !socketcan_->connected()) {
      level = DiagnosticStatus::ERROR;
      summary = socketcan_->status();
    } else if (last_.decision.transmit && !last_.sent) {
      level = DiagnosticStatus::ERROR;
      summary = "ACC_CONTROL not sent: " + (socketcan_ ? socketcan_->status() : std::string("sink refused"));
    } else if (r == GateReason::kCommandStale || r == GateReason::kCommandNotFinite ||
               r == GateReason::kNoCommand || r == GateReason::kCruiseStateStale ||
               r == GateReason::kNoCruiseState) {
      level = DiagnosticStatus::WARN;
    }
    if (sender_->allow_list().refused() > 0 && level == DiagnosticStatus::OK) {
      level = DiagnosticStatus::WARN;
      summary += "; ids refused by the allow-list";
    }
    stat.summary(level, summary);
    stat.add("read_only", g.config().read_only);
    stat.add("sink", sink_ ? sink_->describe() : "none");
    stat.add("allow_list", sender_->allow_list().describe());
    stat.add("last_reason", toString(r));
    stat.add("last_accel_sent_mps2", last_.decision.command.accel_mps2);
    stat.add("last_accel_requested_mps2", last_.decision.requested_mps2);
    stat.add("last_actuate", last_.decision.command.actuate);
    stat.add("ticks", ticks_);
    for (int i = 0; i < static_cast<int>(GateReason::kCount); ++i) {
      stat.add(std::string("ticks_") + toString(static_cast<GateReason>(i)),
               g.count(static_cast<GateReason>(i)));
    }
    stat.add("clamped", g.clamped_count());
    stat.add("fcw", last_.decision.fcw);
    stat.add("fcw_warnings", sender_->fcw_warnings());
    stat.add("engagements", g.engagements());
    stat.add("frames_sent", sender_->allow_list().sent());
    stat.add("frames_refused_by_allow_list", sender_->allow_list().refused());
    stat.add("frames_failed", sender_->allow_list().failed());
    if (socketcan_) {
      const SocketCanTxCounters& c = socketcan_->counters();
      stat.add("socketcan_status", socketcan_->status());
      stat.add("socketcan_enobufs", c.enobufs);
      stat.add("socketcan_errors", c.other_errors);
      stat.add("socketcan_not_connected", c.not_connected);
      stat.add("socketcan_opens", c.opens);
    }
  }

  std::mutex mutex_;
  std::unique_ptr<SocketCanSink> socketcan_;
  std::unique_ptr<FrameSink> topic_sink_;
  FrameSink* sink_ = nullptr;
  bool publish_sent_ = false;
  std::unique_ptr<AccelCommandSender> sender_;
  AccelCommandSender::Tick last_;
  uint64_t ticks_ = 0;
  ros::Publisher tx_pub_;
  ros::Subscriber cmd_sub_, cruise_sub_;
  ros::Timer timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<middleway::WatchedTopic> cmd_watch_, cruise_watch_;  // tasks of updater_
};

}  // namespace can_to_ros

PLUGINLIB_EXPORT_CLASS(can_to_ros::AccelCommandSenderNodelet, nodelet::Nodelet)
