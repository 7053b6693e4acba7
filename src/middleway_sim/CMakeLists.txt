cmake_minimum_required(VERSION 3.16)
project(middleway_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# gps2vsl: gps2vsl_core's MileMarkerLine is the simulator's I-24 geometry.
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs can_to_ros gps2vsl)
# middleway_common: the units and ParamCheck (headers) for the core, ParamReader for the nodelet;
# found apart so its ROS library never reaches the core's link line.
find_package(middleway_common REQUIRED)
# Debian ships FindGeographicLib.cmake outside the default module path.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

add_message_files(FILES SimTruth.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES middleway_sim_core
  CATKIN_DEPENDS message_runtime std_msgs middleway_common)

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
  src/lockstep.cpp
  src/sim_node_config.cpp
  src/drive_summary.cpp)
target_include_directories(middleway_sim_core PUBLIC include ${GeographicLib_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS}
                           ${middleway_common_INCLUDE_DIRS})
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
    test/test_lockstep.cpp
    test/test_readers.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  # The corridor's tables are gps2vsl's (src/gps2vsl/data), the one copy in the workspace.
  get_filename_component(MW_SIM_CORRIDOR_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../gps2vsl/data" ABSOLUTE)
  target_compile_definitions(middleway_sim_core_test PRIVATE
    MW_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    GPS2VSL_DATA_DIR="${MW_SIM_CORRIDOR_DATA}")
  target_link_libraries(middleway_sim_core_test middleway_sim_core)
endif()

# libFuzzer over the CSV readers (RDS field, leader, VSL schedule), in the sanitizer build
# (clang, MW_SANITIZE) as the other packages' fuzzers; bounded run in ctest.
if(MW_SANITIZE AND CATKIN_ENABLE_TESTING AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(middleway_sim_fuzz_readers test/fuzz_readers.cpp)
  target_compile_options(middleway_sim_fuzz_readers PRIVATE -fsanitize=fuzzer)
  target_link_options(middleway_sim_fuzz_readers PRIVATE -fsanitize=fuzzer)
  target_link_libraries(middleway_sim_fuzz_readers middleway_sim_core)
  add_test(NAME middleway_sim_fuzz_readers COMMAND middleway_sim_fuzz_readers -max_total_time=20 -rss_limit_mb=1024 -max_len=4096)
endif()

add_executable(derive_vsl_schedule src/tools/derive_vsl_schedule.cpp)
target_link_libraries(derive_vsl_schedule middleway_sim_core)
set_target_properties(derive_vsl_schedule PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

if(NOT MW_SANITIZE)
  find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib rosbag_storage topic_tools rosgraph_msgs sensor_msgs can_to_ros
               middleway_controller message_generation std_msgs gps2vsl)
  # The simulator is a nodelet in the car's manager (lockstep in process; sim_nodelet.cpp).
  add_library(middleway_sim_nodelet src/ros/sim_nodelet.cpp)
  target_include_directories(middleway_sim_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(middleway_sim_nodelet middleway_sim_core ${catkin_LIBRARIES} ${middleway_common_LIBRARIES})
  add_dependencies(middleway_sim_nodelet ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)
  target_compile_options(middleway_sim_nodelet PRIVATE -Wall -Wextra)
  install(TARGETS middleway_sim_core middleway_sim_nodelet
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
  install(TARGETS derive_vsl_schedule RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
  install(DIRECTORY test/scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test)

  catkin_install_python(PROGRAMS scripts/drive scripts/demo scripts/bench_speed scripts/budget scripts/determinism_check DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    # Closed-loop scenarios: the whole stack (launch/sim.launch) through the simulator.
    foreach(s leader_brake cut_in vsl_drop feed_outage gps_loss radar_dropout stop_and_go)
      add_rostest(test/scenario_${s}.test)
    endforeach()
    # Regression: the stack in replay reproduces the recorded /middleway/state.
    add_rostest(test/regression_replay.test)
    # Lockstep: the same drive (through a VSL drop at 40 s) at unlimited speed twice, 10x and
    # 1x gives identical summaries and recorded /middleway/state and /sim/truth.
    add_test(NAME middleway_sim_determinism
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/determinism_check
                     --factors 0,0,10,1 --duration 45 --
                     --no-traffic --leader ${CMAKE_CURRENT_SOURCE_DIR}/test/scenarios/leader_steady.csv
                     --schedule ${CMAKE_CURRENT_SOURCE_DIR}/test/scenarios/schedule_drop_70_30.csv)
    set_tests_properties(middleway_sim_determinism PROPERTIES TIMEOUT 400)
    # Every committed bag (bags/) still matches the message definitions it is replayed against.
    add_test(NAME bags_match_message_definitions
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/../../bags/check_bags.py)
  endif()
endif()
