// SpeedController as a nodelet: middleway/speed_setpoint + /car/lead -> /car/cruise/accel_cmd
// and /middleway/state. One cycle per setpoint (per ego-speed message); a watchdog timer
// reports cycles that did not happen because the ego speed went stale.
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <can_to_ros/AccelCommand.h>
#include <can_to_ros/LeadVehicle.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <middleway_common/topic_watch.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "middleway_controller/ControllerConfig.h"
#include "middleway_controller/MiddlewayState.h"
#include "middleway_controller/SpeedSetpoint.h"
#include "middleway_controller/core/speed_controller.h"
#include "middleway_controller/ros/conversions.h"
#include "params_ros.h"
#include "reconfigure_gate.h"

namespace middleway_controller {

// The mode enum and the message's constants are one definition.
static_assert(static_cast<uint8_t>(Mode::kDisengaged) == MiddlewayState::MODE_DISENGAGED &&
                  static_cast<uint8_t>(Mode::kNormal) == MiddlewayState::MODE_NORMAL &&
                  static_cast<uint8_t>(Mode::kVsl) == MiddlewayState::MODE_VSL &&
                  static_cast<uint8_t>(Mode::kMiddleway) == MiddlewayState::MODE_MIDDLEWAY &&
                  static_cast<uint8_t>(Mode::kCbf) == MiddlewayState::MODE_CBF,
              "Mode values are MiddlewayState's MODE_*");

class ControllerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // The defaults (core structs), overridden by parameters.
    StartParams<SpeedControllerConfig, ControllerInputRates> params;
    if (!readStartParams(getName(), pnh, params, VisitStart<VisitController, VisitControllerRates>{}))
      return;  // failStart: nothing subscribed
    const SpeedControllerConfig& cfg = params.config;
    apply(cfg);
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<ControllerConfig>>(config_mutex_, pnh);
    reconfigure_->setCallback([this](ControllerConfig& c, uint32_t) { configure(c); });

    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID("middleway_controller");
    updater_->add("speed controller", this, &ControllerNodelet::diagnose);
    // Before the subscriptions: their callbacks tick these.
    setpoint_watch_ = std::make_unique<middleway::WatchedTopic>(nh.resolveName("middleway/speed_setpoint"),
                                                                *updater_, params.rates.speed_setpoint);
    lead_watch_ = std::make_unique<middleway::WatchedTopic>(nh.resolveName("car/lead"), *updater_, params.rates.lead);

    pub_cmd_ = nh.advertise<can_to_ros::AccelCommand>("car/cruise/accel_cmd", 10);
    pub_state_ = nh.advertise<MiddlewayState>("middleway/state", 10);
    const auto hints = ros::TransportHints().tcpNoDelay();
    sub_setpoint_ = nh.subscribe("middleway/speed_setpoint", 10, &ControllerNodelet::onSetpoint, this, hints);
    sub_lead_ = nh.subscribe("car/lead", 10, &ControllerNodelet::onLead, this, hints);
    // At the updater's period, forced: update() skips a tick that comes a little early.
    diag_timer_ = nh.createTimer(ros::Duration(updater_->getPeriod()),
                                 [this](const ros::TimerEvent&) { updater_->force_update(); });
    watchdog_timer_ = nh.createTimer(ros::Duration(1.0 / cfg.watchdog_rate_hz), &ControllerNodelet::onWatchdog, this);
  }

  void apply(const SpeedControllerConfig& cfg) {
    controller_.setConfig(cfg);
    ego_fresh_.setMaxAge(cfg.max_ego_age_s);
  }

  // dynamic_reconfigure: a bad request is refused, the old config kept and the request reverted.
  void configure(ControllerConfig& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    SpeedControllerConfig next;
    if (!reconfigure_gate_.admit(getName(), c, controller_.config(), next, VisitController{})) return;
    apply(next);
  }

  void onLead(const can_to_ros::LeadVehicle::ConstPtr& msg) {
    lead_watch_->tick(msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(msg->header.stamp.toSec()) ||
        (msg->valid && !allFinite({msg->distance_m, msg->rel_speed_mps}))) {
      ++rejected_nonfinite_;
      return;
    }
    lead_ = LeadMeasurement{static_cast<bool>(msg->valid), msg->distance_m, msg->rel_speed_mps,
                            msg->header.stamp.toSec()};
  }

  void onSetpoint(const SpeedSetpoint::ConstPtr& sp) {
    setpoint_watch_->tick(sp->header.stamp);
    auto state = boost::make_shared<MiddlewayState>();
    can_to_ros::AccelCommand::Ptr cmd;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double now_s = ros::Time::now().toSec();
      const double t_s = sp->header.stamp.toSec();
      ego_fresh_.mark(t_s);
      last_setpoint_ = sp;
      fillFromSetpoint(*sp, *state);
      state->header.stamp = sp->header.stamp;
      state->stale_ego = ego_fresh_.stale(now_s);  // delayed (or future-stamped) ego speed
      ControlInput in;
      in.t_s = t_s;
      in.engaged = sp->engaged;
      in.v_ego_mps = sp->v_ego_mps;
      in.v_des_mps = sp->v_des_mps;
      in.selector_mode = static_cast<Mode>(sp->mode);
      in.lead = lead_;
      if (state->stale_ego) {
        // No command: can_to_ros stops actuating when commands stop. The next fresh cycle
        // restarts the ramp from the current speed.
        controller_.reset();
        state->mode = MiddlewayState::MODE_DISENGAGED;
        ++cycles_without_command_;
      } else {
        const ControlOutput out = controller_.step(in);
        fillFromOutput(out, *state);
        // Stale cruise: we do not know whether the driver still wants control: no command.
        state->command_published = !sp->stale_cruise;
        if (state->command_published) {
          cmd = boost::make_shared<can_to_ros::AccelCommand>();
          cmd->header.stamp = sp->header.stamp;  // the time of the inputs it was computed from
          cmd->accel_mps2 = out.u_mps2;
          cmd->fcw = out.fcw.fcw;  // the car's chime (can_to_ros)
          ++commands_;
        } else {
          ++cycles_without_command_;
        }
      }
      state->lead_age_s = lead_ ? t_s - lead_->t_s : std::numeric_limits<double>::quiet_NaN();
      state->stale_lead = !lead_ || !(t_s - lead_->t_s <= controller_.config().cbf.lead_max_age_s);
      state->rejected_nonfinite = sp->rejected_nonfinite + rejected_nonfinite_;
      last_mode_ = state->mode;
      last_u_ = state->u_mps2;
      last_fcw_ = state->fcw;
      last_fcw_reason_ = state->fcw_reason;
      last_hold_back_ = state->hold_back && state->engaged;
      last_hold_back_reason_ = state->hold_back_reason;
    }
    if (cmd) pub_cmd_.publish(cmd);
    state->pipeline_latency_s = ros::WallTime::now().toSec() - sp->input_received.toSec();
    pub_state_.publish(state);
  }

  // The "every cycle" state also when there is no cycle: the ego speed stopped arriving.
  void onWatchdog(const ros::TimerEvent&) {
    MiddlewayState::Ptr state;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double now_s = ros::Time::now().toSec();
      if (!ego_fresh_.stale(now_s) || now_s == 0.0) return;
      controller_.reset();
      state = boost::make_shared<MiddlewayState>();
      if (last_setpoint_) fillFromSetpoint(*last_setpoint_, *state);
      state->header.stamp = ros::Time::now();
      state->mode = MiddlewayState::MODE_DISENGAGED;
      state->mode_name = modeName(Mode::kDisengaged);
      state->engaged = false;
      state->stale_ego = true;
      state->stale_lead = true;
      state->command_published = false;
      state->u_mps2 = std::numeric_limits<double>::quiet_NaN();
      state->rejected_nonfinite = rejected_nonfinite_ + (last_setpoint_ ? last_setpoint_->rejected_nonfinite : 0);
      state->pipeline_latency_s = std::numeric_limits<double>::quiet_NaN();
      last_mode_ = state->mode;
      ++watchdog_reports_;
    }
    pub_state_.publish(state);
  }

  static void fillFromSetpoint(const SpeedSetpoint& sp, MiddlewayState& s) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mode = sp.mode;
    s.mode_name = modeName(static_cast<Mode>(sp.mode));
    s.engaged = sp.engaged;
    s.v_ego_mps = sp.v_ego_mps;
    s.v_pr_mps = sp.v_pr_mps;
    s.v_pr_valid = sp.v_pr_valid;
    s.num_observations = sp.num_observations;
    s.v_vsl_mps = sp.v_vsl_mps;
    s.vsl_valid = sp.vsl_valid;
    s.v_set_mps = sp.v_set_mps;
    s.v_offset_mps = sp.v_offset_mps;
    s.v_mid_mps = sp.v_mid_mps;
    s.v_des_mps = sp.v_des_mps;
    s.v_ramp_mps = s.u_nom_mps2 = s.u_mps2 = s.gap_m = s.v_lead_mps = nan;
    s.u_safe_mps2 = s.u_tg_mps2 = s.u_ca_mps2 = s.lead_age_s = nan;
    s.stale_cruise = sp.stale_cruise;
    s.stale_radar = sp.stale_radar;
    s.stale_vsl = sp.stale_vsl;
  }

  static void fillFromOutput(const ControlOutput& out, MiddlewayState& s) {
    copyControlOutput(out, s);
    s.mode_name = modeName(out.mode);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool stale = ego_fresh_.stale(ros::Time::now().toSec());
    using diagnostic_msgs::DiagnosticStatus;
    if (stale) {
      stat.summary(DiagnosticStatus::ERROR, "ego speed stale: no command");
    } else if (last_fcw_) {
      stat.summary(DiagnosticStatus::ERROR, "forward-collision warning: " + last_fcw_reason_);
    } else if (last_hold_back_) {
      stat.summary(DiagnosticStatus::WARN, "holding back: " + last_hold_back_reason_);
    } else {
      stat.summary(DiagnosticStatus::OK, "commanding");
    }
    stat.add("mode", modeName(static_cast<Mode>(last_mode_)));
    stat.add("u_mps2", last_u_);
    stat.add("fcw", last_fcw_);
    stat.add("fcw_reason", last_fcw_reason_);
    stat.add("fcw_warnings", controller_.fcw().warnings());
    stat.add("hold_back", last_hold_back_);
    stat.add("hold_back_reason", last_hold_back_reason_);
    stat.add("commands_published", commands_);
    stat.add("cycles_without_command", cycles_without_command_);
    stat.add("watchdog_reports", watchdog_reports_);
    stat.add("rejected_nonfinite", rejected_nonfinite_);
    reconfigure_gate_.diagnose(stat);
  }

  std::mutex mutex_;
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ControllerConfig>> reconfigure_;
  SpeedController controller_;
  InputFreshness ego_fresh_;
  std::optional<LeadMeasurement> lead_;
  SpeedSetpoint::ConstPtr last_setpoint_;
  ReconfigureGate<ControllerConfig> reconfigure_gate_;
  uint8_t last_mode_ = MiddlewayState::MODE_DISENGAGED;
  double last_u_ = 0.0;
  bool last_fcw_ = false, last_hold_back_ = false;
  std::string last_fcw_reason_, last_hold_back_reason_;
  uint64_t rejected_nonfinite_ = 0, commands_ = 0, cycles_without_command_ = 0, watchdog_reports_ = 0;
  ros::Publisher pub_cmd_, pub_state_;
  ros::Subscriber sub_setpoint_, sub_lead_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<middleway::WatchedTopic> setpoint_watch_, lead_watch_;  // tasks of updater_
  ros::Timer diag_timer_, watchdog_timer_;
};

}  // namespace middleway_controller

PLUGINLIB_EXPORT_CLASS(middleway_controller::ControllerNodelet, nodelet::Nodelet)
