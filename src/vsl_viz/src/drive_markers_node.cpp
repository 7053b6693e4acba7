// Stand-alone node: loads DriveMarkersNodelet in its own process.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "drive_markers");
  nodelet::Loader loader;
  nodelet::M_string remappings(ros::names::getRemappings());
  nodelet::V_string my_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "vsl_viz/DriveMarkersNodelet", remappings, my_argv)) {
    ROS_FATAL("vsl_viz: could not load vsl_viz/DriveMarkersNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
