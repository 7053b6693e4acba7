<launch>
  <!-- The car (RAV4 TSS2): SocketCAN in on both buses, ACC_CONTROL out on the powertrain bus.

       roslaunch launch/vehicle.launch                       # can0 powertrain, can1 radar
       roslaunch launch/vehicle.launch read_only:=true       # data collection: transmit nothing
       roslaunch launch/vehicle.launch powertrain_iface:=vcan0 radar_iface:=vcan1

       Topics: car/state, car/cruise, car/lead, car/radar/tracks, car/can/rx (receiver);
       car/cruise/accel_cmd in, car/can/tx out (sender); /diagnostics from both. -->
  <arg name="read_only" default="false" doc="listen only: the ACC_CONTROL sender opens no socket and sends nothing"/>
  <arg name="powertrain_iface" default="can0" doc="powertrain bus (bus 0): vehicle state, cruise, ACC_CONTROL out"/>
  <arg name="radar_iface" default="can1" doc="radar bus (bus 1): TRACK_A/B"/>
  <arg name="id_filter" default="none" doc="kernel id filter of the receiver: none (car/can/rx records every frame) | topics (only ids the topic map decodes)"/>
  <arg name="max_command_age_s" default="0.2" doc="older acceleration commands are not acted on"/>
  <arg name="legacy_topics" default="false" doc="also publish the deployment's topic names"/>
  <arg name="manager" default="vehicle_manager"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true"/>

  <node pkg="nodelet" type="nodelet" name="can_receiver" output="screen"
        args="load can_to_ros/CanReceiverNodelet $(arg manager)">
    <param name="source" value="socketcan"/>
    <!-- One receiver, two interfaces: the position in the list is the bus index. -->
    <param name="interface" value="$(arg powertrain_iface),$(arg radar_iface)"/>
    <param name="powertrain_bus" value="0"/>
    <param name="radar_bus" value="1"/>
    <param name="socketcan_id_filter" value="$(arg id_filter)"/>
    <param name="legacy_topics" value="$(arg legacy_topics)"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="accel_command_sender" output="screen"
        args="load can_to_ros/AccelCommandSenderNodelet $(arg manager)">
    <param name="sink" value="socketcan"/>
    <param name="iface" value="$(arg powertrain_iface)"/>
    <param name="bus" value="0"/>
    <param name="read_only" value="$(arg read_only)"/>
    <param name="rate_hz" value="30.0"/>
    <param name="max_command_age_s" value="$(arg max_command_age_s)"/>
    <rosparam param="allowed_ids">[835]</rosparam>  <!-- ACC_CONTROL 0x343 only -->
  </node>
</launch>
