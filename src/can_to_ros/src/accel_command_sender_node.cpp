// accel_command_sender_node: AccelCommandSenderNodelet as a standalone node.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "accel_command_sender");
  nodelet::Loader loader;
  const nodelet::M_string remappings = ros::names::getRemappings();
  const nodelet::V_string my_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "can_to_ros/AccelCommandSenderNodelet", remappings,
                   my_argv)) {
    ROS_FATAL("could not load can_to_ros/AccelCommandSenderNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
