<!-- Replays a middleway bag with rviz:
       roslaunch launch/replay.launch bag:=bags/viz_scene.bag [rate:=1.0] [start:=0] [rviz:=true]
     Sim time from the bag (/clock, use_sim_time); vsl_viz draws the radar tracks, the lead, the
     gantries with their posted limits, the ego car and the controller panel from the bag's
     topics. The post-drive report of the same bag: rosrun vsl_viz report (see its README). -->
<launch>
  <arg name="bag" doc="the bag to play (absolute path, or relative to roslaunch's working directory)"/>
  <arg name="rate" default="1.0" doc="playback rate factor"/>
  <arg name="start" default="0" doc="seconds into the bag to start at"/>
  <arg name="delay" default="2" doc="wall seconds before playing, so that rviz and vsl_viz subscribe first"/>
  <arg name="loop" default="false" doc="play the bag again and again"/>
  <arg name="rviz" default="true" doc="start rviz"/>
  <arg name="rviz_config" default="$(find vsl_viz)/rviz/replay.rviz"/>

  <arg name="loop_flag" value="$(eval '-l' if str(arg('loop')).lower() in ['true', '1'] else '')"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="rosbag" type="play" name="player" required="true"
        args="--clock -r $(arg rate) -s $(arg start) -d $(arg delay) $(arg loop_flag) $(arg bag)"/>

  <include file="$(find vsl_viz)/launch/drive_markers.launch"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
