// Stand-alone node: loads the gps2vsl nodelet in its own process (`rosrun gps2vsl gps2vsl`).
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "gps2vsl");
  nodelet::Loader loader;
  const nodelet::M_string remap(ros::names::getRemappings());
  const nodelet::V_string args(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "gps2vsl/Gps2VslNodelet", remap, args)) {
    ROS_FATAL("gps2vsl: could not load the nodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
