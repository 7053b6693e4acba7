<?xml version="1.0"?>
<package format="3">
  <name>middleway_sim</name>
  <version>0.1.0</version>
  <description>Software in the loop on real I-24 data: a virtual RAV4 that speaks CAN through the
    project's codec, longitudinal dynamics, radar, GPS along the real I-24 geometry, traffic
    from the real roadside radar (RDS) speed field, a derived VSL schedule, and the drive command.</description>
  <maintainer email="middleway@example.org">middleway developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>rosbag_storage</depend>
  <depend>topic_tools</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>middleway_common</depend>
  <depend>can_to_ros</depend>
  <depend>gps2vsl</depend>
  <depend>middleway_controller</depend>
  <build_depend>message_generation</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>geographiclib</depend>
  <depend>nlohmann-json</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
