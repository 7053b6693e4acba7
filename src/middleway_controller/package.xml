<?xml version="1.0"?>
<package format="3">
  <name>middleway_controller</name>
  <version>0.1.0</version>
  <description>The middleway law: prevailing speed from radar, the speed selector between the
    posted limit and traffic, a ramp, a P controller and a control barrier function, as nodelets.</description>
  <maintainer email="middleway@example.org">middleway developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>middleway_common</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>can_to_ros</depend>
  <depend>gps2vsl</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>pluginlib</depend>
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>rosbag</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>middleway_common</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-yaml</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
