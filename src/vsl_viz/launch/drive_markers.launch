<!-- The drive view: DriveMarkersNodelet (as its own node, or in a nodelet manager given by
     `manager`) publishing /vsl_viz/markers and map -> base_link -> radar; rviz optional.
     On the car:  roslaunch vsl_viz drive_markers.launch rviz:=true  (live config).
     The parameters' defaults live in the core (include/vsl_viz/core/drive_markers_config.h);
     an argument left empty here sets nothing, so the core's default applies. -->
<launch>
  <arg name="manager" default="" doc="a nodelet manager to load into; empty: a stand-alone node"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find vsl_viz)/rviz/live.rviz"/>
  <arg name="rate_hz" default="" doc="marker publication rate (core default 10 Hz)"/>
  <arg name="gantry_radius_m" default="" doc="gantries drawn within this distance of the car (core default 1500 m)"/>
  <arg name="gantry_table" default="" doc="the corridor's gantries (core default: gps2vsl's data/gantries.csv)"/>
  <arg name="mile_marker_line" default="" doc="the corridor's mile-marker line (core default: gps2vsl's data/mm_locations.csv)"/>

  <!-- the private parameters of the node below, set once for either way of running it -->
  <param if="$(eval rate_hz != '')" name="drive_markers/rate_hz" type="double" value="$(arg rate_hz)"/>
  <param if="$(eval gantry_radius_m != '')" name="drive_markers/gantry_radius_m" type="double" value="$(arg gantry_radius_m)"/>
  <param if="$(eval gantry_table != '')" name="drive_markers/gantry_table" value="$(arg gantry_table)"/>
  <param if="$(eval mile_marker_line != '')" name="drive_markers/mile_marker_line" value="$(arg mile_marker_line)"/>

  <node if="$(eval manager == '')" pkg="vsl_viz" type="drive_markers_node" name="drive_markers" output="log"/>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="drive_markers"
        args="load vsl_viz/DriveMarkersNodelet $(arg manager)" output="log"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
