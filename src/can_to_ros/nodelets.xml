<library path="lib/libcan_to_ros_nodelets">
  <class name="can_to_ros/CanReceiverNodelet" type="can_to_ros::CanReceiverNodelet" base_class_type="nodelet::Nodelet">
    <description>CAN frames (candump/CSV log, the simulator's /sim/can/frames, SocketCAN) to the typed
      vehicle topics car/state, car/cruise, car/lead, car/radar/tracks and the raw car/can/rx.</description>
  </class>
  <class name="can_to_ros/AccelCommandSenderNodelet" type="can_to_ros::AccelCommandSenderNodelet"
         base_class_type="nodelet::Nodelet">
    <description>ACC_CONTROL (0x343) sender: safety gate, transmit allow-list, fixed rate,
      FCW chime (ACC_HUD 0x411), SocketCAN or topic sink, diagnostics.</description>
  </class>
</library>
