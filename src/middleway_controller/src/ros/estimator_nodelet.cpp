// PrevailingSpeedEstimator as a nodelet: /car/radar/tracks + /car/state -> middleway/prevailing_speed.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <can_to_ros/RadarTracks.h>
#include <can_to_ros/VehicleState.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <middleway_common/topic_watch.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "middleway_controller/EstimatorConfig.h"
#include "middleway_controller/PrevailingSpeed.h"
#include "middleway_controller/core/prevailing_speed_estimator.h"
#include "middleway_controller/ros/conversions.h"
#include "params_ros.h"
#include "reconfigure_gate.h"

namespace middleway_controller {

class EstimatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    // The defaults (core structs), overridden by parameters.
    StartParams<PrevailingSpeedConfig, EstimatorInputRates> params;
    if (!readStartParams(getName(), pnh, params, VisitStart<VisitEstimator, VisitEstimatorRates>{}))
      return;  // failStart: nothing subscribed
    estimator_.setConfig(params.config);
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<EstimatorConfig>>(config_mutex_, pnh);
    reconfigure_->setCallback([this](EstimatorConfig& c, uint32_t) { configure(c); });

    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID("middleway_controller");
    updater_->add("prevailing speed", this, &EstimatorNodelet::diagnose);
    // Before the subscriptions: their callbacks tick these.
    state_watch_ = std::make_unique<middleway::WatchedTopic>(nh.resolveName("car/state"), *updater_,
                                                             params.rates.car_state);
    tracks_watch_ = std::make_unique<middleway::WatchedTopic>(nh.resolveName("car/radar/tracks"), *updater_,
                                                              params.rates.radar_tracks);

    pub_ = nh.advertise<PrevailingSpeed>("middleway/prevailing_speed", 10);
    sub_state_ = nh.subscribe("car/state", 10, &EstimatorNodelet::onVehicleState, this,
                              ros::TransportHints().tcpNoDelay());
    sub_tracks_ = nh.subscribe("car/radar/tracks", 10, &EstimatorNodelet::onRadarTracks, this,
                               ros::TransportHints().tcpNoDelay());
    // At the updater's period, forced: update() skips a tick that comes a little early.
    diag_timer_ = nh.createTimer(ros::Duration(updater_->getPeriod()),
                                 [this](const ros::TimerEvent&) { updater_->force_update(); });
  }

  // dynamic_reconfigure: a bad request is refused, the old config kept and the request reverted.
  void configure(EstimatorConfig& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    PrevailingSpeedConfig next;
    if (!reconfigure_gate_.admit(getName(), c, estimator_.config(), next, VisitEstimator{})) return;
    estimator_.setConfig(next);
  }

  void onVehicleState(const can_to_ros::VehicleState::ConstPtr& msg) {
    state_watch_->tick(msg->header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!ego_history_.add(msg->header.stamp.toSec(), msg->speed_mps)) ++rejected_nonfinite_;
  }

  void onRadarTracks(const can_to_ros::RadarTracks::ConstPtr& msg) {
    tracks_watch_->tick(msg->header.stamp);
    auto out = boost::make_shared<PrevailingSpeed>();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double t_s = msg->header.stamp.toSec();
      // The ego speed at the radar stamp (interpolated between the ego samples around it).
      const std::optional<double> v_ego = ego_history_.at(t_s, estimator_.config().max_ego_age_s);
      if (!v_ego) {
        ++cycles_without_ego_;
      } else {
        std::vector<RadarTrackObservation> tracks;
        tracks.reserve(msg->tracks.size());
        for (const auto& t : msg->tracks) tracks.push_back(toObservation(t));
        estimator_.addRadarCycle(t_s, *v_ego, tracks);
      }
      last_ = estimator_.estimate(t_s);
      out->header.stamp = msg->header.stamp;
      out->valid = last_.v_pr_mps.has_value();
      out->v_pr_mps = last_.v_pr_mps.value_or(0.0);
      out->num_observations = static_cast<uint32_t>(last_.num_observations);
      out->num_distinct_tracks = static_cast<uint32_t>(last_.num_distinct_tracks);
      out->window_s = estimator_.config().window_s;
      out->rejected_nonfinite = estimator_.rejectedNonFinite() + rejected_nonfinite_;
      ++cycles_;
    }
    pub_.publish(out);  // shared_ptr: zero-copy to subscribers in the same manager
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const uint64_t rejected = estimator_.rejectedNonFinite() + rejected_nonfinite_;
    if (cycles_ == 0) {
      // Whether tracks arrive (and how fast) is the car/radar/tracks topic status.
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "no radar cycle yet");
    } else if (rejected > 0) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "non-finite inputs rejected");
    } else if (!last_.v_pr_mps) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "v_pr none: too few observations");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "v_pr valid");
    }
    stat.add("v_pr_mps", last_.v_pr_mps.value_or(0.0));
    stat.add("num_observations", last_.num_observations);
    stat.add("num_distinct_tracks", last_.num_distinct_tracks);
    stat.add("radar_cycles", cycles_);
    stat.add("cycles_without_fresh_ego_speed", cycles_without_ego_);
    stat.add("rejected_nonfinite", rejected);
    reconfigure_gate_.diagnose(stat);
  }

  std::mutex mutex_;
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<EstimatorConfig>> reconfigure_;
  PrevailingSpeedEstimator estimator_;
  PrevailingSpeedEstimate last_{};
  ReconfigureGate<EstimatorConfig> reconfigure_gate_;
  EgoSpeedHistory ego_history_;
  uint64_t rejected_nonfinite_ = 0, cycles_ = 0, cycles_without_ego_ = 0;
  ros::Publisher pub_;
  ros::Subscriber sub_state_, sub_tracks_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<middleway::WatchedTopic> state_watch_, tracks_watch_;  // tasks of updater_
  ros::Timer diag_timer_;
};

}  // namespace middleway_controller

PLUGINLIB_EXPORT_CLASS(middleway_controller::EstimatorNodelet, nodelet::Nodelet)
