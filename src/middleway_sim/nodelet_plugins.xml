<library path="lib/libmiddleway_sim_nodelet">
  <class name="middleway_sim/SimNodelet" type="middleway_sim::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>The simulator in lockstep with the stack, loaded into the car's nodelet manager
      (launch/sim.launch): /clock, the virtual RAV4's CAN bus, GPS and ground truth.</description>
  </class>
</library>
