cmake_minimum_required(VERSION 3.16)
project(middleway_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# gps2vsl: gps2vsl_core's MileMarkerLine is the simulator's I-24 geometry.
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs can_to_ros gps2vsl)
# Debian ships FindGeographicLib.cmake outside the default module path.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

add_message_files(FILES SimTruth.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES middleway_sim_core
  CATKIN_DEPENDS message_runtime std_msgs)

if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# ROS-free core: dynamics, I-24 geometry, RDS field, traffic, radar, VSL schedule, driver.
add_library(middleway_sim_core
  src/csv.cpp
  src/longitudinal_dynamics.cpp
  src/rds_speed_field.cpp
  src/leader_profile.cpp
  src/traffic.cpp
  src/radar_model.cpp
  src/vsl_schedule.cpp
  src/can_emitter.cpp
  src/simulation.cpp
  src/drive_summary.cpp)
target_include_directories(middleway_sim_core PUBLIC include ${GeographicLib_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})
target_link_libraries(middleway_sim_core PUBLIC ${GeographicLib_LIBRARIES} ${catkin_LIBRARIES})
add_dependencies(middleway_sim_core ${catkin_EXPORTED_TARGETS})
target_compile_options(middleway_sim_core PRIVATE -Wall -Wextra)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(middleway_sim_core_test
    test/main.cpp
    test/test_dynamics.cpp
    test/test_rds_field.cpp
    test/test_traffic.cpp
    test/test_radar.cpp
    test/test_vsl_schedule.cpp
    test/test_can_emitter.cpp
    test/test_simulation.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  # The corridor's tables are gps2vsl's (src/gps2vsl/data), the one copy in the workspace.
  get_filename_component(MW_SIM_CORRIDOR_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../gps2vsl/data" ABSOLUTE)
  target_compile_definitions(middleway_sim_core_test PRIVATE
    MW_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    GPS2VSL_DATA_DIR="${MW_SIM_CORRIDOR_DATA}")
  target_link_libraries(middleway_sim_core_test middleway_sim_core)
endif()

add_executable(derive_vsl_schedule src/tools/derive_vsl_schedule.cpp)
target_link_libraries(derive_vsl_schedule middleway_sim_core)
set_target_properties(derive_vsl_schedule PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
# The node's own parsers on a drive's inputs, run by `drive` before anything starts.
add_executable(check_drive_inputs src/tools/check_drive_inputs.cpp)
target_link_libraries(check_drive_inputs ${PROJECT_NAME}_core)
set_target_properties(check_drive_inputs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

if(NOT MW_SANITIZE)
  find_package(catkin REQUIRED COMPONENTS roscpp rosgraph_msgs sensor_msgs can_to_ros
               middleway_controller message_generation std_msgs gps2vsl)
  find_package(CURL REQUIRED)
  add_executable(sim_node src/ros/sim_node.cpp)
  target_include_directories(sim_node PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(sim_node middleway_sim_core ${catkin_LIBRARIES} CURL::libcurl)
  add_dependencies(sim_node ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)

  catkin_install_python(PROGRAMS scripts/drive DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(PROGRAMS scripts/demo DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  catkin_install_python(PROGRAMS scripts/soak DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS check_drive_inputs RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    # Closed-loop scenarios: the whole stack (launch/sim.launch) through the simulator.
    foreach(s leader_brake cut_in vsl_drop feed_outage gps_loss radar_dropout stop_and_go)
      add_rostest(test/scenario_${s}.test)
    endforeach()
    # The drive summary against hand calculations, the paper rule's tolerance from the message.
    catkin_add_gtest(${PROJECT_NAME}_summary_test test/main.cpp test/test_drive_summary.cpp)
    target_include_directories(${PROJECT_NAME}_summary_test PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${PROJECT_NAME}_summary_test ${PROJECT_NAME}_core)
    add_dependencies(${PROJECT_NAME}_summary_test ${catkin_EXPORTED_TARGETS})
    # drive's argument check: generated bad inputs give exit 2, one line, no file touched.
    add_test(NAME ${PROJECT_NAME}_drive_args
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_drive_args.py)
    # The soak, 10 simulated minutes (the 4-hour run is `rosrun middleway_sim soak --hours 4`):
    # faults every 2 min reflected on /diagnostics within their limits, no crash, RSS flat.
    add_test(NAME ${PROJECT_NAME}_soak_10min
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/soak --minutes 10
                     --fault-every-s 120 --out ${CMAKE_BINARY_DIR}/${PROJECT_NAME}_soak_10min)
    set_tests_properties(${PROJECT_NAME}_soak_10min PROPERTIES TIMEOUT 400)
    # Regression: the stack in replay reproduces the recorded /middleway/state.
    add_rostest(test/regression_replay.test)
    # Every committed bag (bags/) still matches the message definitions it is replayed against.
    add_test(NAME bags_match_message_definitions
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/../../bags/check_bags.py)
  endif()
endif()
