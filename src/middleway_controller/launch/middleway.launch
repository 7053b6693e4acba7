<!-- The middleway pipeline: estimator, selector and controller nodelets in one manager
     (zero-copy: messages between them pass as shared pointers).
     separate:=true runs the same three stages as separate processes (node wrappers). -->
<launch>
  <arg name="manager" default="middleway_manager"/>
  <!-- start_manager:=false loads the nodelets into an existing manager of that name
       (e.g. the one can_to_ros runs in), for zero-copy from the vehicle interface too -->
  <arg name="start_manager" default="true"/>
  <arg name="separate" default="false"/>
  <arg name="params" default="$(find middleway_controller)/config/middleway.yaml"/>
  <arg name="output" default="log"/>

  <rosparam command="load" file="$(arg params)"/>

  <group unless="$(arg separate)">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="$(arg output)">
      <param name="num_worker_threads" value="2"/>
    </node>
    <!-- The loaders need no time: under use_sim_time the /clock would wake each for nothing
         (launch/vehicle.launch says more); the nodelets take the manager's time. -->
    <node pkg="nodelet" type="nodelet" name="prevailing_speed_estimator"
          args="load middleway_controller/EstimatorNodelet $(arg manager)" output="$(arg output)">
      <remap from="/clock" to="clock_unused_by_loader"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="speed_selector"
          args="load middleway_controller/SelectorNodelet $(arg manager)" output="$(arg output)">
      <remap from="/clock" to="clock_unused_by_loader"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="speed_controller"
          args="load middleway_controller/ControllerNodelet $(arg manager)" output="$(arg output)">
      <remap from="/clock" to="clock_unused_by_loader"/>
    </node>
  </group>

  <group if="$(arg separate)">
    <node pkg="middleway_controller" type="estimator_node" name="prevailing_speed_estimator" output="$(arg output)"/>
    <node pkg="middleway_controller" type="selector_node" name="speed_selector" output="$(arg output)"/>
    <node pkg="middleway_controller" type="controller_node" name="speed_controller" output="$(arg output)"/>
  </group>
</launch>
