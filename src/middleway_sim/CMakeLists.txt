cmake_minimum_required(VERSION 3.16)
project(middleway_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The core's dependencies (gps2vsl_core's MileMarkerLine is the simulator's I-24 geometry;
# middleway_common: units and ParamCheck, headers only for the core) and the ROS layer's (not
# built in the sanitizer build, which builds the ROS-free cores).
find_package(catkin REQUIRED COMPONENTS can_to_ros gps2vsl message_generation middleway_common
             middleway_controller nodelet pluginlib rosbag_storage roscpp rosgraph_msgs sensor_msgs std_msgs
             topic_tools)
# The core links the two libraries it uses, never roscpp.
set(MW_SIM_CORE_LIBRARIES ${can_to_ros_LIBRARIES} ${gps2vsl_LIBRARIES})
# Debian ships FindGeographicLib.cmake outside the default module path.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

add_message_files(FILES SimTruth.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_radar ${PROJECT_NAME}_fleet
  CATKIN_DEPENDS can_to_ros gps2vsl message_runtime middleway_common middleway_controller std_msgs)

if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include_directories(include)
include_directories(SYSTEM ${GeographicLib_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})

# ROS-free core: dynamics, I-24 geometry, RDS field, traffic, radar, VSL schedule, driver,
# lockstep arithmetic, the node's configuration and data loading.
# The RAV4 radar model alone (no GPS, CAN or feed code, so no libcurl), for the core and the fleet.
add_library(${PROJECT_NAME}_radar src/core/radar_model.cpp)
target_compile_options(${PROJECT_NAME}_radar PRIVATE -Wall -Wextra)

add_library(${PROJECT_NAME}_core
  src/core/can_emitter.cpp
  src/core/csv.cpp
  src/core/drive_summary.cpp
  src/core/leader_profile.cpp
  src/core/lockstep.cpp
  src/core/longitudinal_dynamics.cpp
  src/core/rds_speed_field.cpp
  src/core/sim_node_config.cpp
  src/core/simulation.cpp
  src/core/traffic.cpp
  src/core/vsl_schedule.cpp)
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${PROJECT_NAME}_radar ${GeographicLib_LIBRARIES} ${MW_SIM_CORE_LIBRARIES})
add_dependencies(${PROJECT_NAME}_core ${catkin_EXPORTED_TARGETS})
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

# Many controlled vehicles in a traffic simulator (middleway_sumo): the radar model and the
# controller's MiddlewayPipeline per vehicle, one call per step (core/fleet.h). It links the
# radar model, not the whole core: middleway_sumo loads it next to SUMO's own bundled libcurl and
# OpenLDAP, and Debian's (the core's, through gps2vsl) must not share a link group with those.
add_library(${PROJECT_NAME}_fleet src/core/fleet.cpp)
target_link_libraries(${PROJECT_NAME}_fleet PUBLIC ${PROJECT_NAME}_radar ${middleway_controller_LIBRARIES})
# Every symbol resolved at link time (not in the sanitizer build: its runtime comes with the
# executables).
if(NOT MW_SANITIZE)
  target_link_options(${PROJECT_NAME}_radar PRIVATE -Wl,--no-undefined)
  target_link_options(${PROJECT_NAME}_fleet PRIVATE -Wl,--no-undefined)
endif()
target_compile_options(${PROJECT_NAME}_fleet PRIVATE -Wall -Wextra)

add_executable(derive_vsl_schedule src/tools/derive_vsl_schedule.cpp)
target_link_libraries(derive_vsl_schedule ${PROJECT_NAME}_core)
# The node's own parsers on a drive's inputs, run by `drive` before anything starts.
add_executable(check_drive_inputs src/tools/check_drive_inputs.cpp)
target_link_libraries(check_drive_inputs ${PROJECT_NAME}_core)

install(TARGETS ${PROJECT_NAME}_radar ${PROJECT_NAME}_core ${PROJECT_NAME}_fleet
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS derive_vsl_schedule check_drive_inputs RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/main.cpp
    test/test_can_emitter.cpp
    test/test_dynamics.cpp
    test/test_lockstep.cpp
    test/test_radar.cpp
    test/test_rds_field.cpp
    test/test_readers.cpp
    test/test_simulation.cpp
    test/test_traffic.cpp
    test/test_vsl_schedule.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  # The corridor's tables are gps2vsl's (src/gps2vsl/data), the one copy in the workspace.
  get_filename_component(MW_SIM_CORRIDOR_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../gps2vsl/data" ABSOLUTE)
  target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE
    MW_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    GPS2VSL_DATA_DIR="${MW_SIM_CORRIDOR_DATA}")
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core)
  # The fleet (radar model + pipelines per step) against hand calculations.
  catkin_add_gtest(${PROJECT_NAME}_fleet_test test/main.cpp test/test_fleet.cpp)
  target_link_libraries(${PROJECT_NAME}_fleet_test ${PROJECT_NAME}_fleet)

  # libFuzzer over the CSV readers (RDS field, leader, VSL schedule), in the sanitizer build
  # (clang, MW_SANITIZE) as the other packages' fuzzers; bounded run in ctest.
  if(MW_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # A test tool, not installed (catkin_lint reports it without a line, so the pragma is the
    # file's; every other target is installed).
    #catkin_lint: ignore uninstalled_target
    add_executable(${PROJECT_NAME}_fuzz_readers test/fuzz_readers.cpp)
    target_compile_options(${PROJECT_NAME}_fuzz_readers PRIVATE -fsanitize=fuzzer)
    target_link_options(${PROJECT_NAME}_fuzz_readers PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${PROJECT_NAME}_fuzz_readers ${PROJECT_NAME}_core)
    add_test(NAME ${PROJECT_NAME}_fuzz_readers
             COMMAND ${PROJECT_NAME}_fuzz_readers -max_total_time=20 -rss_limit_mb=1024 -max_len=4096)
  endif()
endif()

if(NOT MW_SANITIZE)
  # The simulator is a nodelet in the car's manager (lockstep in process; sim_nodelet.cpp).
  add_library(${PROJECT_NAME}_nodelet src/ros/sim_nodelet.cpp)
  target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${middleway_common_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)
  target_compile_options(${PROJECT_NAME}_nodelet PRIVATE -Wall -Wextra)
  # The standalone node: rosrun middleway_sim sim_node (exit 1 when the nodelet refuses).
  middleway_add_nodelet_node(sim_node NODELET_TYPE ${PROJECT_NAME}/SimNodelet
    LIBRARY ${PROJECT_NAME}_nodelet NODE_NAME middleway_sim)
  install(TARGETS ${PROJECT_NAME}_nodelet
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
  install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

  # Python binding of the radar model's constants: middleway_sim.radar, next to
  # the messages in devel's python path (and installed there), as middleway_controller.pipeline.
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  set_target_properties(${PROJECT_NAME}_radar ${PROJECT_NAME}_core ${PROJECT_NAME}_fleet PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(${PROJECT_NAME}_radar_py MODULE src/py/radar_module.cpp)
  target_link_libraries(${PROJECT_NAME}_radar_py PRIVATE ${PROJECT_NAME}_radar pybind11::module)
  set_target_properties(${PROJECT_NAME}_radar_py PROPERTIES OUTPUT_NAME radar PREFIX ""
    SUFFIX ".${Python3_SOABI}${CMAKE_SHARED_MODULE_SUFFIX}" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
  install(TARGETS ${PROJECT_NAME}_radar_py LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
  install(DIRECTORY test/scenarios DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test)

  catkin_install_python(PROGRAMS scripts/bench_speed scripts/budget scripts/determinism_check scripts/downsample_bag.py
                        scripts/drive scripts/soak DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(PROGRAMS scripts/demo DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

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
    # Every numeric parameter of the simulator nodelet: NaN, +-Inf, a negative and an
    # out-of-range value each refuse the start (exit 1, the parameter named).
    add_test(NAME ${PROJECT_NAME}_param_refusal
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/param_refusal_test.py
                     --node $<TARGET_FILE:sim_node>)
    set_tests_properties(${PROJECT_NAME}_param_refusal PROPERTIES TIMEOUT 400)
    # The soak, 10 simulated minutes (the 4-hour run is `rosrun middleway_sim soak --hours 4`):
    # faults every 2 min reflected on /diagnostics within their limits, no crash, RSS flat.
    add_test(NAME ${PROJECT_NAME}_soak_10min
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/soak --minutes 10
                     --fault-every-s 120 --out ${CMAKE_BINARY_DIR}/${PROJECT_NAME}_soak_10min)
    set_tests_properties(${PROJECT_NAME}_soak_10min PROPERTIES TIMEOUT 400)
    # Regression: the stack in replay reproduces the recorded /middleway/state.
    add_rostest(test/regression_replay.test)
    # Lockstep: the same drive at unlimited speed twice, 10x and 1x gives identical summaries
    # and recorded /middleway/state and /sim/truth, across two drops of the posted limit
    # (70 -> 50 mph at 15.5 s, -> 30 at 24.15 s, 60 ms before a fetch): gps2vsl's feed fetches
    # are in the lockstep (its `lockstep` parameter, the feed server's --clock request).
    add_test(NAME ${PROJECT_NAME}_determinism
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/determinism_check
                     --factors 0,0,10,1 --duration 30 --
                     --no-traffic --leader ${CMAKE_CURRENT_SOURCE_DIR}/test/scenarios/leader_steady.csv
                     --schedule ${CMAKE_CURRENT_SOURCE_DIR}/test/scenarios/schedule_drops_70_50_30.csv)
    set_tests_properties(${PROJECT_NAME}_determinism PROPERTIES TIMEOUT 400)
    # Every committed bag (bags/) still matches the message definitions it is replayed against.
    add_test(NAME bags_match_message_definitions
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/../../bags/check_bags.py)
  endif()
endif()
