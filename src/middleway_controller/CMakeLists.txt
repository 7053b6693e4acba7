cmake_minimum_required(VERSION 3.16)
project(middleway_controller)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(MW_SANITIZE "build only the ROS-free core, its gtests and fuzzers, with ASan/UBSan" OFF)

if(MW_SANITIZE)
  find_package(catkin REQUIRED COMPONENTS message_generation std_msgs middleway_common can_to_ros)
else()
  find_package(catkin REQUIRED COMPONENTS message_generation std_msgs middleway_common roscpp nodelet
    pluginlib can_to_ros gps2vsl diagnostic_updater dynamic_reconfigure)
endif()

add_message_files(FILES MiddlewayState.msg PrevailingSpeed.msg SpeedSetpoint.msg)
generate_messages(DEPENDENCIES std_msgs)

if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
else()
  generate_dynamic_reconfigure_options(cfg/Estimator.cfg cfg/Selector.cfg cfg/Controller.cfg)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES middleway_controller_core
  CATKIN_DEPENDS message_runtime std_msgs middleway_common can_to_ros gps2vsl)

# ---- ROS-free core (src/core): the laws, no roscpp; time as double seconds from message stamps.
# Only header-only ROS-free parts of other packages: ParamCheck, can_to_ros::DriveMode.
add_library(middleway_controller_core
  src/core/prevailing_speed_estimator.cpp
  src/core/speed_selector.cpp
  src/core/speed_ramp.cpp
  src/core/cbf_filter.cpp
  src/core/forward_collision_warning.cpp
  src/core/speed_controller.cpp
  src/core/params.cpp)
target_include_directories(middleway_controller_core PUBLIC include
  ${middleway_common_INCLUDE_DIRS} ${can_to_ros_INCLUDE_DIRS})
target_compile_options(middleway_controller_core PRIVATE -Wall -Wextra)

# ---- Tools (src/tools), ROS-free: the parameter tables as JSON, the README's figures and tables.
add_executable(middleway_controller_print_defaults src/tools/print_defaults.cpp)
target_link_libraries(middleway_controller_print_defaults middleway_controller_core)
add_executable(cbf_closed_loop_trace src/tools/cbf_closed_loop_trace.cpp)
target_link_libraries(cbf_closed_loop_trace middleway_controller_core)
add_executable(middleway_controller_fcw_envelope src/tools/fcw_envelope.cpp)
target_link_libraries(middleway_controller_fcw_envelope middleway_controller_core)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(middleway_controller_test_laws test/test_core_laws.cpp)
  target_link_libraries(middleway_controller_test_laws middleway_controller_core)
  catkin_add_gtest(middleway_controller_test_cbf_closed_loop test/test_cbf_closed_loop.cpp)
  target_link_libraries(middleway_controller_test_cbf_closed_loop middleway_controller_core)
  catkin_add_gtest(middleway_controller_test_params test/test_params.cpp)
  target_link_libraries(middleway_controller_test_params middleway_controller_core)
  if(MW_SANITIZE)
    add_executable(middleway_controller_fuzz_pipeline test/fuzz_pipeline.cpp)
    target_compile_options(middleway_controller_fuzz_pipeline PRIVATE -fsanitize=fuzzer)
    target_link_options(middleway_controller_fuzz_pipeline PRIVATE -fsanitize=fuzzer)
    target_link_libraries(middleway_controller_fuzz_pipeline middleway_controller_core)
    add_test(NAME middleway_controller_fuzz_pipeline
      COMMAND middleway_controller_fuzz_pipeline -max_total_time=20 -rss_limit_mb=1024)
  endif()
endif()

install(TARGETS middleway_controller_core middleway_controller_print_defaults cbf_closed_loop_trace
  middleway_controller_fcw_envelope
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(MW_SANITIZE)
  return()
endif()

# ---- ROS layer (src/ros): the three nodelets, their standalone nodes, the latency benchmark.
add_library(middleway_controller_nodelets
  src/ros/estimator_nodelet.cpp
  src/ros/selector_nodelet.cpp
  src/ros/controller_nodelet.cpp)
add_dependencies(middleway_controller_nodelets ${PROJECT_NAME}_gencfg ${${PROJECT_NAME}_EXPORTED_TARGETS}
  ${catkin_EXPORTED_TARGETS})
target_include_directories(middleway_controller_nodelets PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(middleway_controller_nodelets middleway_controller_core ${catkin_LIBRARIES})
target_compile_options(middleway_controller_nodelets PRIVATE -Wall -Wextra)

middleway_add_nodelet_node(estimator_node NODELET_TYPE middleway_controller/EstimatorNodelet
  LIBRARY middleway_controller_nodelets NODE_NAME prevailing_speed_estimator)
middleway_add_nodelet_node(selector_node NODELET_TYPE middleway_controller/SelectorNodelet
  LIBRARY middleway_controller_nodelets NODE_NAME speed_selector)
middleway_add_nodelet_node(controller_node NODELET_TYPE middleway_controller/ControllerNodelet
  LIBRARY middleway_controller_nodelets NODE_NAME speed_controller)

# Latency benchmark (built, not run by ctest): benchmark/run_latency_benchmark.sh
add_executable(middleway_latency_benchmark benchmark/latency_benchmark.cpp)
add_dependencies(middleway_latency_benchmark ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_include_directories(middleway_latency_benchmark PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(middleway_latency_benchmark ${catkin_LIBRARIES})

install(TARGETS middleway_controller_nodelets middleway_latency_benchmark
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config cfg doc DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/plot_cbf_closed_loop.py scripts/plot_fcw_envelope.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- rostests of the ROS layer: replay of the scripted bags through the nodelet manager and,
# the same check, through the standalone nodes; the live pipeline; bad parameters refused.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/scenario_replay.test)
  add_rostest(test/scenario_replay.test ARGS separate:=true rate:=0.5)
  add_rostest(test/radar_rules_replay.test)
  add_rostest(test/live_pipeline.test)
  add_rostest(test/param_refusal.test)
  # .cfg and yaml defaults and ranges against the core structs' (print_defaults)
  add_test(NAME middleway_controller_test_defaults
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_defaults.py)
  set_tests_properties(middleway_controller_test_defaults PROPERTIES ENVIRONMENT
    "PRINT_DEFAULTS=$<TARGET_FILE:middleway_controller_print_defaults>;PYTHONPATH=${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages:/usr/lib/python3/dist-packages")
endif()
