<?xml version="1.0"?>
<package format="3">
  <name>middleway_sumo</name>
  <version>0.1.0</version>
  <description>The middleway controller (middleway_controller's MiddlewayPipeline) on a share p of
    the vehicles of the I-24 westbound corridor in SUMO, penetration sweeps on Ray.</description>
  <maintainer email="middleway@example.org">middleway developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>middleway_controller</build_depend>
  <build_depend>middleway_sim</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <build_depend>zlib</build_depend>
  <exec_depend>middleway_controller</exec_depend>
  <exec_depend>middleway_sim</exec_depend>
  <exec_depend>gps2vsl</exec_depend>
  <exec_depend>vsl_viz</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
</package>
