// The node wrapper of can_to_ros/CanReceiverNodelet (same parameters, same topics).
#include <algorithm>

#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "can_receiver");
  nodelet::Loader loader;
  nodelet::M_string remap(ros::names::getRemappings());
  nodelet::V_string nargv;
  const std::string name = ros::this_node::getName();
  const bool loaded = loader.load(name, "can_to_ros/CanReceiverNodelet", remap, nargv);
  const auto list = loader.listLoadedNodelets();
  if (!loaded || std::find(list.begin(), list.end(), name) == list.end()) {  // onInit failed
    ROS_FATAL("can_to_ros: could not load can_to_ros/CanReceiverNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
