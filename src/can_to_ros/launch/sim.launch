<launch>
  <!-- The receiver on the simulator's bus: CanFrame messages on /sim/can/frames in, the car's
       topics out (the simulator publishes /clock; run with use_sim_time). -->
  <arg name="frame_topic" default="/sim/can/frames"/>
  <node pkg="can_to_ros" type="can_receiver_node" name="can_receiver" output="screen">
    <param name="source" value="topic"/>
    <param name="frame_topic" value="$(arg frame_topic)"/>
  </node>
</launch>
