<launch>
  <!-- Replay a recorded drive (candump or libpanda/strym CSV) as the car's topics.
       roslaunch can_to_ros replay.launch file:=drive.candump [source:=csv] [rate:=1.0]
       With publish_clock (default) the receiver publishes /clock from the log's stamps and
       everything else in this launch runs on that sim time. -->
  <arg name="file"/>
  <arg name="source" default="candump"/>
  <arg name="rate" default="1.0"/>
  <arg name="publish_clock" default="true"/>
  <arg name="legacy_topics" default="false"/>
  <param name="use_sim_time" value="$(arg publish_clock)"/>
  <node pkg="can_to_ros" type="can_receiver_node" name="can_receiver" output="screen" required="true">
    <param name="source" value="$(arg source)"/>
    <param name="file" value="$(arg file)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="publish_clock" value="$(arg publish_clock)"/>
    <param name="legacy_topics" value="$(arg legacy_topics)"/>
  </node>
</launch>
