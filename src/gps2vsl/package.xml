<?xml version="1.0"?>
<package format="3">
  <name>gps2vsl</name>
  <version>0.1.0</version>
  <description>The posted variable speed limit ahead of the car on the I-24 SMART corridor:
    geofence, direction of travel, gantry selection and the live VSL feed over libcurl.</description>
  <maintainer email="middleway@example.org">middleway developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roslib</depend>
  <depend>diagnostic_updater</depend>
  <depend>libcurl</depend>
  <depend>nlohmann-json-dev</depend>
  <depend>geographiclib</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <depend>rosbag</depend>
  <depend>middleway_common</depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
