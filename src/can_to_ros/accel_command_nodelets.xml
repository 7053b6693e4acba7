<library path="lib/libcan_to_ros_accel_command_nodelet">
  <class name="can_to_ros/AccelCommandSenderNodelet" type="can_to_ros::AccelCommandSenderNodelet"
         base_class_type="nodelet::Nodelet">
    <description>ACC_CONTROL (0x343) sender: safety gate, transmit allow-list, fixed rate,
      SocketCAN or topic sink, diagnostics.</description>
  </class>
</library>
