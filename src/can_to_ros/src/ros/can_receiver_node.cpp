// The node wrapper of can_to_ros/CanReceiverNodelet (same parameters, same topics).
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "can_receiver");
  nodelet::Loader loader;
  nodelet::M_string remap(ros::names::getRemappings());
  nodelet::V_string nargv;
  if (!loader.load(ros::this_node::getName(), "can_to_ros/CanReceiverNodelet", remap, nargv)) {
    ROS_FATAL("can_to_ros: could not load can_to_ros/CanReceiverNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
