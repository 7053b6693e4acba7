<library path="lib/libgps2vsl_nodelet">
  <class name="gps2vsl/Gps2VslNodelet" type="gps2vsl::Gps2VslNodelet" base_class_type="nodelet::Nodelet">
    <description>The posted VSL ahead of the car on I-24: /gps/fix in, /vsl/state out, feed fetched with libcurl.</description>
  </class>
</library>
