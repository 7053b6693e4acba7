<library path="lib/libcan_to_ros_nodelet">
  <class name="can_to_ros/CanReceiverNodelet" type="can_to_ros::CanReceiverNodelet" base_class_type="nodelet::Nodelet">
    <description>CAN frames (candump/CSV log, the simulator's /sim/can/frames, SocketCAN) to the typed
      vehicle topics car/state, car/cruise, car/lead, car/radar/tracks and the raw car/can/rx.</description>
  </class>
</library>
