<library path="lib/libvsl_viz_nodelet">
  <class name="vsl_viz/DriveMarkersNodelet" type="vsl_viz::DriveMarkersNodelet" base_class_type="nodelet::Nodelet">
    <description>MarkerArray of a middleway drive (radar tracks, lead, gantries with their posted
      limits, ego car, controller panel) and the map -> base_link -> radar transforms.</description>
  </class>
</library>
