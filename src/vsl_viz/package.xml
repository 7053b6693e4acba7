<?xml version="1.0"?>
<package format="3">
  <name>vsl_viz</name>
  <version>0.1.0</version>
  <description>rviz markers for a middleway drive, the post-drive report, and the roadside-radar
    latency analysis.</description>
  <maintainer email="middleway@example.org">middleway developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>visualization_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>can_to_ros</depend>
  <depend>gps2vsl</depend>
  <depend>middleway_controller</depend>
  <depend>middleway_common</depend>
  <depend>eigen</depend>
  <depend>geographiclib</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
