# rostests of the ROS layer (replay of the scripted input bag through the nodelet manager and,
# the same check, through the three node wrappers as separate processes).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/scenario_replay.test)
  add_rostest(test/scenario_replay.test ARGS separate:=true rate:=0.5)
  add_rostest(test/radar_rules_replay.test)
  add_rostest(test/live_pipeline.test)
endif()
