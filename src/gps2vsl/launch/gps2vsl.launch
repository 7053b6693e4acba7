<!-- gps2vsl: /gps/fix in, /vsl/state out. Stand-alone node by default; with manager:=NAME it is
     loaded into that nodelet manager instead. -->
<launch>
  <arg name="feed_url" default="http://127.0.0.1:8765/vsl"/>
  <arg name="feed_layout" default="deployed"/>
  <arg name="verify_tls" default="true"/>
  <arg name="deployed_topics" default="false"/>
  <arg name="manager" default=""/>
  <arg name="output" default="screen"/>
  <arg name="params" default="$(find gps2vsl)/launch/gps2vsl_params.yaml"/>

  <node if="$(eval manager == '')" pkg="gps2vsl" type="gps2vsl" name="gps2vsl" output="$(arg output)">
    <rosparam command="load" file="$(arg params)"/>
    <param name="feed_url" value="$(arg feed_url)"/>
    <param name="feed_layout" value="$(arg feed_layout)"/>
    <param name="verify_tls" value="$(arg verify_tls)"/>
    <param name="deployed_topics" value="$(arg deployed_topics)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="gps2vsl"
        args="load gps2vsl/Gps2VslNodelet $(arg manager)" output="$(arg output)">
    <!-- The loader needs no time (the nodelet takes the manager's): no /clock to wake it -->
    <remap from="/clock" to="clock_unused_by_loader"/>
    <rosparam command="load" file="$(arg params)"/>
    <param name="feed_url" value="$(arg feed_url)"/>
    <param name="feed_layout" value="$(arg feed_layout)"/>
    <param name="verify_tls" value="$(arg verify_tls)"/>
    <param name="deployed_topics" value="$(arg deployed_topics)"/>
  </node>
</launch>
