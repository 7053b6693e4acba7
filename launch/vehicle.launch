<launch>
  <!-- The car (RAV4 TSS2): the whole middleway stack. SocketCAN in on both buses, ACC_CONTROL
       out on the powertrain bus, gps2vsl on the car's GPS (/gps/fix) and the VSL feed, and the
       middleway controller, all nodelets in one manager (zero-copy from the vehicle interface to
       the controller). The simulator runs this same file with bus:=sim (launch/sim.launch).

       roslaunch launch/vehicle.launch feed_url:=https://...      # can0 powertrain, can1 radar
       roslaunch launch/vehicle.launch read_only:=true            # data collection: transmit nothing
       roslaunch launch/vehicle.launch powertrain_iface:=vcan0 radar_iface:=vcan1

       Topics: car/state, car/cruise, car/lead, car/radar/tracks, car/can/rx (receiver);
       car/cruise/accel_cmd in, car/can/tx out (sender); /vsl/state (gps2vsl);
       /middleway/state (controller); /diagnostics from all. -->
  <arg name="bus" default="socketcan" doc="socketcan: the car's interfaces | sim: the simulator's bus (/sim/can/frames in, /car/can/tx out)"/>
  <arg name="read_only" default="false" doc="listen only: the ACC_CONTROL sender opens no socket and sends nothing"/>
  <arg name="powertrain_iface" default="can0" doc="powertrain bus (bus 0): vehicle state, cruise, ACC_CONTROL out"/>
  <arg name="radar_iface" default="can1" doc="radar bus (bus 1): TRACK_A/B"/>
  <arg name="id_filter" default="none" doc="kernel id filter of the receiver: none (car/can/rx records every frame) | topics (only ids the topic map decodes)"/>
  <arg name="max_command_age_s" default="0.2" doc="older acceleration commands are not acted on"/>
  <arg name="legacy_topics" default="false" doc="also publish the deployment's topic names"/>
  <arg name="feed_url" default="http://127.0.0.1:8765/vsl" doc="the VSL feed (the live feed's https URL on the car)"/>
  <arg name="feed_layout" default="deployed" doc="deployed (list of rows) | project (documented map)"/>
  <arg name="verify_tls" default="true"/>
  <arg name="controller" default="true" doc="run the middleway controller (false: vehicle interface and gps2vsl only)"/>
  <arg name="manager" default="vehicle_manager"/>
  <arg name="output" default="screen"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="$(arg output)" required="true"/>

  <!-- Each loader below only asks the manager to load its nodelet and keeps a bond with it
       (steady timers): it needs no time. Under use_sim_time (the simulator) the /clock at 100 Hz
       woke each loader for nothing: 0.3-0.4 % of a core each in scripts/budget. The remap is
       passed to the nodelet too, which does not use /clock (its time is the manager's). -->
  <node pkg="nodelet" type="nodelet" name="can_receiver" output="$(arg output)"
        args="load can_to_ros/CanReceiverNodelet $(arg manager)">
    <remap from="/clock" to="clock_unused_by_loader"/>
    <param if="$(eval bus == 'sim')" name="source" value="topic"/>
    <param if="$(eval bus == 'sim')" name="frame_topic" value="/sim/can/frames"/>
    <param unless="$(eval bus == 'sim')" name="source" value="socketcan"/>
    <!-- One receiver, two interfaces: the position in the list is the bus index. -->
    <param name="interface" value="$(arg powertrain_iface),$(arg radar_iface)"/>
    <param name="socketcan_id_filter" value="$(arg id_filter)"/>
    <param name="legacy_topics" value="$(arg legacy_topics)"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="accel_command_sender" output="$(arg output)"
        args="load can_to_ros/AccelCommandSenderNodelet $(arg manager)">
    <remap from="/clock" to="clock_unused_by_loader"/>
    <param name="sink" value="$(eval 'topic' if bus == 'sim' else 'socketcan')"/>
    <param name="iface" value="$(arg powertrain_iface)"/>
    <param name="read_only" value="$(arg read_only)"/>
    <param name="max_command_age_s" value="$(arg max_command_age_s)"/>
    <!-- The transmit allow-list (11-bit ids on the sender's bus 0): ACC_CONTROL 0x343 and the
         FCW chime ACC_HUD 0x411 (sent only around a forward-collision warning). Every other
         parameter keeps its default from can_to_ros's AccelSenderConfig. -->
    <rosparam param="allowed_ids">[835, 1041]</rosparam>
  </node>

  <!-- Posted limits: gps2vsl in the same manager. -->
  <include file="$(find gps2vsl)/launch/gps2vsl.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="feed_url" value="$(arg feed_url)"/>
    <arg name="feed_layout" value="$(arg feed_layout)"/>
    <arg name="verify_tls" value="$(arg verify_tls)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <!-- The middleway controller: estimator, selector and controller nodelets in the same manager. -->
  <include if="$(arg controller)" file="$(find middleway_controller)/launch/middleway.launch">
    <arg name="start_manager" value="false"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
