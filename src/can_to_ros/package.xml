<?xml version="1.0"?>
<package format="3">
  <name>can_to_ros</name>
  <version>0.1.0</version>
  <description>Vehicle interface of the RAV4 TSS2: a CAN codec generated from a DBC at build time,
    frame sources (SocketCAN, candump and libpanda/strym CSV logs), typed ROS topics, and the
    allow-listed ACC_CONTROL command output.</description>
  <maintainer email="middleway@example.org">middleway developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>middleway_common</depend>
  <depend>diagnostic_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>rosbag</depend>
  <depend>diagnostic_updater</depend>
  <depend>rosgraph_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>pluginlib</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-yaml</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
