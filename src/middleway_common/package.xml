<?xml version="1.0"?>
<package format="2">
  <name>middleway_common</name>
  <version>0.1.0</version>
  <description>What every middleway package shares: unit constants, parameter checks and the ROS
    parameter reader, the CMake function that makes a nodelet's standalone node, and the one
    way to find the workspace's launch/ and bags/.</description>
  <maintainer email="middleway@example.com">middleway</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>roslib</depend>
  <exec_depend>rospy</exec_depend>
  <depend>pluginlib</depend>
  <test_depend>rosunit</test_depend>

  <export>
    <!-- test only: the nodelet behind middleway_common_test_param_probe -->
    <nodelet plugin="${prefix}/test/param_probe_plugins.xml"/>
  </export>
</package>
