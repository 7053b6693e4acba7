<!-- The whole middleway stack driving the virtual RAV4 of middleway_sim, on simulated time.
     launch/vehicle.launch (the car's launch file) with bus:=sim, i.e. SocketCAN swapped for the simulator's bus:
       can_to_ros receiver  source:=topic  (reads /sim/can/frames instead of can0)
       ACC_CONTROL sender   sink:=topic    (publishes /car/can/tx instead of writing can0)
     plus gps2vsl against the VSL feed server (a derived schedule on ROS time) and the
     middleway_controller pipeline (its own launch file, unchanged).
     Usually started by `rosrun middleway_sim drive` (which derives the schedule, picks the
     ports and prints the summary); by hand:
       roslaunch launch/sim.launch schedule:=/tmp/s.csv rds:=... summary:=/tmp/s.json bag:=/tmp/d.bag -->
<launch>
  <arg name="rds" default="$(find vsl_viz)/data/rds/2024-07-08.csv" doc="RDS file (ASMx layout); empty: no traffic"/>
  <arg name="traffic" default="true"/>
  <arg name="leader" default="" doc="leader CSV time_s,speed_mps[,lane]"/>
  <arg name="schedule" doc="feed server schedule CSV (time_s on ROS time)"/>
  <arg name="feed_port" default="18940"/>
  <arg name="summary" default=""/>
  <arg name="bag" default="" doc="bag to record; empty: none"/>
  <arg name="bag_topics" default="/clock /sim/truth /middleway/state /vsl/state /gps/fix /car/state /car/cruise /car/lead /car/radar/tracks /car/cruise/accel_cmd"/>
  <arg name="duration" default="0" doc="simulated seconds; 0: until the end of the road"/>
  <arg name="start_offset" default="3600" doc="seconds into the RDS file at the start (3600: 07:00 local)"/>
  <arg name="start_mm" default="69.9"/>
  <arg name="end_mm" default="53.4"/>
  <arg name="initial_speed" default="25.0"/>
  <arg name="time_factor" default="0" doc="at most this many simulated seconds per wall second; 0: as fast as the stack allows (lockstep)"/>
  <arg name="driver" default="1:mode=normal,1:set=75,5:engage"/>
  <arg name="events" default=""/>
  <arg name="seed" default="1"/>
  <arg name="radar_dropout_probability" default="0.02"/>
  <arg name="leader_gap" default="40.0"/>
  <arg name="rviz" default="false"/>
  <arg name="output" default="log"/>
  <arg name="sim_required" default="true" doc="the launch ends with the drive (false under rostest, which ends it)"/>

  <param name="/use_sim_time" value="true"/>
  <!-- One worker thread in the car's manager: the nodelets' callbacks run one at a time in the
       order their inputs were published, so a step's result never depends on thread timing
       (the simulator's lockstep, sim_nodelet.cpp). -->
  <param name="/vehicle_manager/num_worker_threads" value="1"/>

  <!-- The simulator: /clock, the virtual car's CAN bus, GPS, ground truth; a nodelet in the car's
       manager, in lockstep with the stack (src/middleway_sim/src/ros/sim_nodelet.cpp). The drive
       ends the manager (required, in vehicle.launch) and with it the launch, unless sim_required is false. -->
  <node pkg="nodelet" type="nodelet" name="middleway_sim" output="screen"
        args="load middleway_sim/SimNodelet vehicle_manager">
    <param name="rds" value="$(arg rds)"/>
    <param name="traffic" value="$(arg traffic)"/>
    <param name="leader" value="$(arg leader)"/>
    <param name="schedule" value="$(arg schedule)"/>
    <param name="mm_locations" value="$(find gps2vsl)/data/mm_locations.csv"/>
    <param name="gantries" value="$(find gps2vsl)/data/gantries.csv"/>
    <param name="summary" value="$(arg summary)"/>
    <param name="feed_control_url" value="http://127.0.0.1:$(arg feed_port)/control"/>
    <param name="duration_s" value="$(arg duration)"/>
    <param name="start_offset_s" value="$(arg start_offset)"/>
    <param name="start_mm" value="$(arg start_mm)"/>
    <param name="end_mm" value="$(arg end_mm)"/>
    <param name="initial_speed_mps" value="$(arg initial_speed)"/>
    <param name="time_factor" value="$(arg time_factor)"/>
    <param name="driver" value="$(arg driver)"/>
    <param name="events" value="$(arg events)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="radar_dropout_probability" value="$(arg radar_dropout_probability)"/>
    <param name="leader_gap_m" value="$(arg leader_gap)"/>
    <param name="shutdown_at_end" value="$(arg sim_required)"/>
    <!-- The bag is recorded by the simulator itself, in process and in lockstep (complete at any speed). -->
    <param name="bag" value="$(arg bag)"/>
    <param name="bag_topics" value="$(arg bag_topics)"/>
  </node>

  <!-- Posted limits: the feed server answers for the simulated time each request asks for
       (gps2vsl in vehicle.launch fetches it in lockstep: the next line). -->
  <node pkg="gps2vsl" type="vsl_feed_server" name="vsl_feed_server" required="true" output="$(arg output)"
        args="--schedule $(arg schedule) --layout deployed --port $(arg feed_port) --clock request"/>
  <!-- Simulation only: gps2vsl fetches on its timer ticks, asks for the tick's simulated time and
       waits for the answer before it publishes (gps2vsl's README, `lockstep`); the simulator waits
       for every tick, so a changed limit arrives on the same cycle at any speed. -->
  <param name="/gps2vsl/lockstep" value="true"/>

  <!-- The car's own launch file, unchanged but for the bus: the receiver reads /sim/can/frames
       instead of can0/can1 and the ACC_CONTROL sender publishes /car/can/tx instead of writing can0. -->
  <include file="$(dirname)/vehicle.launch">
    <arg name="bus" value="sim"/>
    <arg name="feed_url" value="http://127.0.0.1:$(arg feed_port)/vsl"/>
    <arg name="feed_layout" value="deployed"/>
    <!-- screen: the manager's output is the simulator's (progress, end of the drive, errors) -->
    <arg name="output" value="screen"/>
  </include>


  <include if="$(arg rviz)" file="$(find vsl_viz)/launch/drive_markers.launch">
    <arg name="rviz" value="true"/>
  </include>
</launch>
