<library path="lib/libmiddleway_common_param_probe">
  <class name="middleway_common/ParamProbeNodelet" type="middleway::ParamProbeNodelet" base_class_type="nodelet::Nodelet">
    <description>Test only: reads and validates two parameters.</description>
  </class>
</library>
