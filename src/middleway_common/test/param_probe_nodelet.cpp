// A nodelet for middleway_common's own test: reads two parameters with ParamReader, validates
// them with ParamCheck and refuses to start on a bad one, as every node of the workspace does.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <middleway_common/param_check.h>
#include <middleway_common/ros_params.h>

namespace middleway {

class ParamProbeNodelet : public nodelet::Nodelet {
  void onInit() override {
    double gain = 0.8;
    int count = 3;
    ParamReader reader(getPrivateNodeHandle());
    reader.get("gain", gain);
    reader.get("count", count);
    reader.warnUnknown();
    ParamCheck check;
    check.range("gain", gain, 0.0, 5.0).integer("count", count, 1, 10);
    if (!acceptOrFailStart("param_probe", reader, check)) return;
    ROS_INFO("param_probe started: gain=%g count=%d", gain, count);
    timer_ = getNodeHandle().createWallTimer(ros::WallDuration(0.05), [](const ros::WallTimerEvent&) {
      ros::requestShutdown();  // started fine: leave at once, exit 0
    }, true);
  }
  ros::WallTimer timer_;
};

}  // namespace middleway

PLUGINLIB_EXPORT_CLASS(middleway::ParamProbeNodelet, nodelet::Nodelet)
