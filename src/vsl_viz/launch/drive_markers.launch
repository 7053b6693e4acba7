<!-- The drive view: DriveMarkersNodelet (as its own node, or in a nodelet manager given by
     `manager`) publishing /vsl_viz/markers and map -> base_link -> radar; rviz optional.
     On the car:  roslaunch vsl_viz drive_markers.launch rviz:=true  (live config). -->
<launch>
  <arg name="manager" default="" doc="a nodelet manager to load into; empty: a stand-alone node"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find vsl_viz)/rviz/live.rviz"/>
  <arg name="rate_hz" default="10.0" doc="marker publication rate"/>
  <arg name="gantry_radius_m" default="1500.0" doc="gantries drawn within this distance of the car"/>
  <arg name="gantry_table" default="$(find gps2vsl)/data/gantries.csv" doc="the corridor's gantries (gps2vsl's table)"/>
  <arg name="mile_marker_line" default="$(find gps2vsl)/data/mm_locations.csv" doc="the corridor's mile-marker line (gps2vsl's table)"/>

  <node if="$(eval manager == '')" pkg="vsl_viz" type="drive_markers_node" name="drive_markers" output="log">
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="gantry_radius_m" value="$(arg gantry_radius_m)"/>
    <param name="gantry_table" value="$(arg gantry_table)"/>
    <param name="mile_marker_line" value="$(arg mile_marker_line)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="drive_markers"
        args="load vsl_viz/DriveMarkersNodelet $(arg manager)" output="log">
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="gantry_radius_m" value="$(arg gantry_radius_m)"/>
    <param name="gantry_table" value="$(arg gantry_table)"/>
    <param name="mile_marker_line" value="$(arg mile_marker_line)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
