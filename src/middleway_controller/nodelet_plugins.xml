<library path="lib/libmiddleway_controller_nodelets">
  <class name="middleway_controller/EstimatorNodelet" type="middleway_controller::EstimatorNodelet" base_class_type="nodelet::Nodelet">
    <description>PrevailingSpeedEstimator: /car/radar/tracks + /car/state -> middleway/prevailing_speed</description>
  </class>
  <class name="middleway_controller/SelectorNodelet" type="middleway_controller::SelectorNodelet" base_class_type="nodelet::Nodelet">
    <description>SpeedSelector: mux + middleway law -> middleway/speed_setpoint</description>
  </class>
  <class name="middleway_controller/ControllerNodelet" type="middleway_controller::ControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>Ramp, P, barriers, limits -> /car/cruise/accel_cmd and /middleway/state</description>
  </class>
  <class name="middleway_controller/ClockProbe" type="middleway_controller::ClockProbe" base_class_type="nodelet::Nodelet">
    <description>Answers ~ping with this process's ROS time: lockstep replays (test/test_pipeline_equals_nodelets.py)</description>
  </class>
</library>
