// SpeedSelector as a nodelet: /car/state, /car/cruise, /vsl/state and the prevailing speed ->
// middleway/speed_setpoint, one per ego-speed message (the controller's cycle).
#include <memory>
#include <mutex>
#include <string>

#include <can_to_ros/CruiseState.h>
#include <can_to_ros/VehicleState.h>
#include <can_to_ros/core/drive_mode.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <middleway_common/topic_watch.h>
#include <dynamic_reconfigure/server.h>
#include <gps2vsl/VslState.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "middleway_controller/MiddlewayState.h"
#include "middleway_controller/PrevailingSpeed.h"
#include "middleway_controller/SelectorConfig.h"
#include "middleway_controller/SpeedSetpoint.h"
#include "middleway_controller/core/input_freshness.h"
#include "middleway_controller/core/speed_selector.h"
#include "middleway_controller/ros/conversions.h"
#include "params_ros.h"
#include "reconfigure_gate.h"

namespace middleway_controller {

static_assert(static_cast<uint8_t>(can_to_ros::DriveMode::kNormal) == can_to_ros::VehicleState::DRIVE_MODE_NORMAL &&
                  static_cast<uint8_t>(can_to_ros::DriveMode::kSport) == can_to_ros::VehicleState::DRIVE_MODE_SPORT &&
                  static_cast<uint8_t>(can_to_ros::DriveMode::kEco) == can_to_ros::VehicleState::DRIVE_MODE_ECO,
              "DriveMode values are VehicleState's DRIVE_MODE_*");

class SelectorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // The defaults (core structs), overridden by parameters.
    StartParams<SpeedSelectorConfig, SelectorInputRates> params;
    if (!readStartParams(getName(), pnh, params, VisitStart<VisitSelector, VisitSelectorRates>{}))
      return;  // failStart: nothing subscribed
    apply(params.config);
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<SelectorConfig>>(config_mutex_, pnh);
    reconfigure_->setCallback([this](SelectorConfig& c, uint32_t) { configure(c); });

    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID("middleway_controller");
    updater_->add("speed selector", this, &SelectorNodelet::diagnose);
    // Before the subscriptions: their callbacks tick these.
    const auto watch = [&](const char* topic, const middleway::TopicRate& rate) {
      return std::make_unique<middleway::WatchedTopic>(nh.resolveName(topic), *updater_, rate);
    };
    state_watch_ = watch("car/state", params.rates.car_state);
    cruise_watch_ = watch("car/cruise", params.rates.cruise);
    vsl_watch_ = watch("vsl/state", params.rates.vsl_state);
    pr_watch_ = watch("middleway/prevailing_speed", params.rates.prevailing_speed);

    pub_ = nh.advertise<SpeedSetpoint>("middleway/speed_setpoint", 10);
    const auto hints = ros::TransportHints().tcpNoDelay();
    sub_state_ = nh.subscribe("car/state", 10, &SelectorNodelet::onVehicleState, this, hints);
    sub_cruise_ = nh.subscribe("car/cruise", 10, &SelectorNodelet::onCruise, this, hints);
    sub_vsl_ = nh.subscribe("vsl/state", 10, &SelectorNodelet::onVsl, this, hints);
    sub_pr_ = nh.subscribe("middleway/prevailing_speed", 10, &SelectorNodelet::onPrevailing, this, hints);
    // At the updater's period, forced: update() skips a tick that comes a little early.
    diag_timer_ = nh.createTimer(ros::Duration(updater_->getPeriod()),
                                 [this](const ros::TimerEvent&) { updater_->force_update(); });
  }

  void apply(const SpeedSelectorConfig& cfg) {
    selector_.setConfig(cfg);
    cruise_fresh_.setMaxAge(cfg.max_cruise_age_s);
    radar_fresh_.setMaxAge(cfg.max_radar_age_s);
    vsl_fresh_.setMaxAge(cfg.max_vsl_age_s);
  }

  // dynamic_reconfigure: a bad request is refused, the old config kept and the request reverted.
  void configure(SelectorConfig& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    SpeedSelectorConfig next;
    if (!reconfigure_gate_.admit(getName(), c, selector_.config(), next, VisitSelector{})) return;
    apply(next);
  }

  void onCruise(const can_to_ros::CruiseState::ConstPtr& msg) {
    cruise_watch_->tick(msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!allFinite({msg->set_speed_mps, msg->header.stamp.toSec()})) {
      ++rejected_nonfinite_;
      return;
    }
    cruise_ = msg;
    cruise_fresh_.mark(msg->header.stamp.toSec());
  }

  void onVsl(const gps2vsl::VslState::ConstPtr& msg) {
    vsl_watch_->tick(msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    // A valid state must carry a finite limit; an invalid one may carry NaN by contract.
    if (!std::isfinite(msg->header.stamp.toSec()) || (msg->valid && !std::isfinite(msg->posted_limit_mps))) {
      ++rejected_nonfinite_;
      return;
    }
    vsl_ = msg;
    vsl_fresh_.mark(msg->header.stamp.toSec());
  }

  void onPrevailing(const PrevailingSpeed::ConstPtr& msg) {
    pr_watch_->tick(msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!allFinite({msg->v_pr_mps, msg->header.stamp.toSec()})) {
      ++rejected_nonfinite_;
      return;
    }
    pr_ = msg;
    radar_fresh_.mark(msg->header.stamp.toSec());
  }

  void onVehicleState(const can_to_ros::VehicleState::ConstPtr& msg) {
    state_watch_->tick(msg->header.stamp);
    const ros::Time received(ros::WallTime::now().toSec());
    auto out = boost::make_shared<SpeedSetpoint>();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!allFinite({msg->speed_mps, msg->header.stamp.toSec()})) {
        ++rejected_nonfinite_;
        return;
      }
      const double now_s = ros::Time::now().toSec();  // sim time in replay
      out->header.stamp = msg->header.stamp;
      out->input_received = received;
      out->stale_cruise = cruise_fresh_.stale(now_s);
      out->stale_radar = radar_fresh_.stale(now_s);
      out->stale_vsl = vsl_fresh_.stale(now_s);

      SpeedSelectorInput in;
      in.v_ego_mps = msg->speed_mps;
      // An unknown drive mode value counts as Normal (the middle offset).
      in.drive_mode = msg->drive_mode <= can_to_ros::VehicleState::DRIVE_MODE_ECO
                          ? static_cast<can_to_ros::DriveMode>(msg->drive_mode)
                          : can_to_ros::DriveMode::kNormal;
      // Stale cruise state: we do not know whether the driver still wants us -> disengaged.
      in.engaged = !out->stale_cruise && cruise_->controls_allowed;
      in.v_set_mps = cruise_ ? cruise_->set_speed_mps : 0.0;
      if (!out->stale_vsl && vsl_->valid && vsl_->in_corridor) in.v_vsl_mps = vsl_->posted_limit_mps;
      if (!out->stale_radar && pr_->valid) in.v_pr_mps = pr_->v_pr_mps;
      const SpeedSelection sel = selector_.select(in);

      out->mode = static_cast<uint8_t>(sel.mode);
      out->engaged = in.engaged;
      out->drive_mode = static_cast<uint8_t>(in.drive_mode);
      out->v_ego_mps = in.v_ego_mps;
      out->v_pr_valid = in.v_pr_mps.has_value();
      out->v_pr_mps = in.v_pr_mps.value_or(0.0);
      out->num_observations = (pr_ && !out->stale_radar) ? pr_->num_observations : 0;
      out->vsl_valid = in.v_vsl_mps.has_value();
      out->v_vsl_mps = in.v_vsl_mps.value_or(std::numeric_limits<double>::quiet_NaN());
      out->v_set_mps = in.v_set_mps;
      out->v_offset_mps = sel.v_offset_mps;
      out->v_mid_mps = sel.v_mid_mps;
      out->v_des_mps = sel.v_des_mps;
      out->rejected_nonfinite = rejected_nonfinite_ + (pr_ ? pr_->rejected_nonfinite : 0);
      last_ = out;
    }
    pub_.publish(out);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!last_) {
      // Whether /car/state arrives (and how fast) is its topic status.
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "no ego speed yet");
      return;
    }
    const bool stale = last_->stale_cruise || last_->stale_radar || last_->stale_vsl;
    stat.summary(stale ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK,
                 stale ? "stale inputs" : "inputs fresh");
    stat.add("mode", modeName(static_cast<Mode>(last_->mode)));
    stat.add("v_des_mps", last_->v_des_mps);
    stat.add("stale_cruise", static_cast<bool>(last_->stale_cruise));
    stat.add("stale_radar", static_cast<bool>(last_->stale_radar));
    stat.add("stale_vsl", static_cast<bool>(last_->stale_vsl));
    stat.add("rejected_nonfinite", rejected_nonfinite_);
    reconfigure_gate_.diagnose(stat);
  }

  std::mutex mutex_;
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<SelectorConfig>> reconfigure_;
  SpeedSelector selector_;
  InputFreshness cruise_fresh_, radar_fresh_, vsl_fresh_;
  can_to_ros::CruiseState::ConstPtr cruise_;
  gps2vsl::VslState::ConstPtr vsl_;
  PrevailingSpeed::ConstPtr pr_;
  SpeedSetpoint::ConstPtr last_;
  ReconfigureGate<SelectorConfig> reconfigure_gate_;
  uint64_t rejected_nonfinite_ = 0;
  ros::Publisher pub_;
  ros::Subscriber sub_state_, sub_cruise_, sub_vsl_, sub_pr_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<middleway::WatchedTopic> state_watch_, cruise_watch_, vsl_watch_, pr_watch_;  // updater_'s
  ros::Timer diag_timer_;
};

}  // namespace middleway_controller

PLUGINLIB_EXPORT_CLASS(middleway_controller::SelectorNodelet, nodelet::Nodelet)
