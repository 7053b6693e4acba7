// Node wrapper: runs one of the package's nodelets in its own process (for running the
// pipeline apart, e.g. to debug one stage or to compare latency against the manager).
// MW_NODELET_TYPE and MW_NODE_NAME come from the build (cmake/ros_layer.cmake).
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, MW_NODE_NAME);
  nodelet::Loader loader(false);  // no manager services: just this nodelet
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string nodelet_argv;
  if (!loader.load(ros::this_node::getName(), MW_NODELET_TYPE, remappings, nodelet_argv)) {
    ROS_FATAL("could not load nodelet %s", MW_NODELET_TYPE);
    return 1;
  }
  ros::spin();
  return 0;
}
