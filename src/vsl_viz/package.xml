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
  <depend>nodelet</depend>
  <depend>visualization_msgs</depend>
  <depend>can_to_ros</depend>
  <depend>gps2vsl</depend>
  <depend>middleway_controller</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>
