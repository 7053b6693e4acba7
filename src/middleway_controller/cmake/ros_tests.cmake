# rostests of the ROS layer (replay of the scripted input bag through the nodelet manager and,
# the same check, through the three node wrappers as separate processes).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/scenario_replay.test)
  add_rostest(test/scenario_replay.test ARGS separate:=true rate:=0.5)
  add_rostest(test/radar_rules_replay.test)
  add_rostest(test/live_pipeline.test)
endif()
# MiddlewayPipeline (ROS-free, Python binding) equals the nodelet chain, in lockstep, on the
# committed controller bags (issue 13). The simulator bag runs the same check:
#   rostest middleway_controller pipeline_equals_nodelets.test bag_name:=sim_controller_replay_wb_0700
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/pipeline_equals_nodelets.test DEPENDENCIES middleway_controller_pipeline_py)
  add_rostest(test/pipeline_equals_nodelets.test ARGS bag_name:=controller_radar_rules
    DEPENDENCIES middleway_controller_pipeline_py)
endif()
