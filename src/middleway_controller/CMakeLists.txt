cmake_minimum_required(VERSION 3.16)
project(middleway_controller)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# MW_SANITIZE is the workspace's one switch (scripts/test.sh), the same name in every package.
#catkin_lint: ignore_once global_var_collision
option(MW_SANITIZE "build only the ROS-free core, its gtests and fuzzers, with ASan/UBSan" OFF)

# The sanitizer build needs only what the ROS-free core uses (header-only parts of
# middleway_common and can_to_ros).
set(${PROJECT_NAME}_DEPS can_to_ros message_generation middleway_common std_msgs)
if(NOT MW_SANITIZE)
  list(APPEND ${PROJECT_NAME}_DEPS diagnostic_updater dynamic_reconfigure gps2vsl nodelet pluginlib roscpp)
endif()
list(SORT ${PROJECT_NAME}_DEPS)
find_package(catkin REQUIRED COMPONENTS ${${PROJECT_NAME}_DEPS})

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
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS can_to_ros gps2vsl message_runtime middleway_common std_msgs)

# ---- ROS-free core (src/core): the laws, no roscpp; time as double seconds from message stamps.
# Only header-only ROS-free parts of other packages: ParamCheck, can_to_ros::DriveMode.
include_directories(include ${catkin_INCLUDE_DIRS})
add_library(${PROJECT_NAME}_core
  src/core/cbf_filter.cpp
  src/core/forward_collision_warning.cpp
  src/core/middleway_pipeline.cpp
  src/core/params.cpp
  src/core/prevailing_speed_estimator.cpp
  src/core/speed_controller.cpp
  src/core/speed_ramp.cpp
  src/core/speed_selector.cpp)
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

# ---- Tools (src/tools), ROS-free: the parameter tables as JSON, the README's figures and tables.
add_executable(${PROJECT_NAME}_print_defaults src/tools/print_defaults.cpp)
target_link_libraries(${PROJECT_NAME}_print_defaults ${PROJECT_NAME}_core)
add_executable(cbf_closed_loop_trace src/tools/cbf_closed_loop_trace.cpp)
target_link_libraries(cbf_closed_loop_trace ${PROJECT_NAME}_core)
add_executable(${PROJECT_NAME}_fcw_envelope src/tools/fcw_envelope.cpp)
target_link_libraries(${PROJECT_NAME}_fcw_envelope ${PROJECT_NAME}_core)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test_laws test/test_core_laws.cpp)
  target_link_libraries(${PROJECT_NAME}_test_laws ${PROJECT_NAME}_core)
  catkin_add_gtest(${PROJECT_NAME}_test_cbf_closed_loop test/test_cbf_closed_loop.cpp)
  target_link_libraries(${PROJECT_NAME}_test_cbf_closed_loop ${PROJECT_NAME}_core)
  catkin_add_gtest(${PROJECT_NAME}_test_params test/test_params.cpp)
  target_link_libraries(${PROJECT_NAME}_test_params ${PROJECT_NAME}_core)
  if(MW_SANITIZE)
    # A test executable of the sanitizer build (run by ctest, never installed).
    #catkin_lint: ignore uninstalled_target
    add_executable(${PROJECT_NAME}_fuzz_pipeline test/fuzz_pipeline.cpp)
    target_compile_options(${PROJECT_NAME}_fuzz_pipeline PRIVATE -fsanitize=fuzzer)
    target_link_options(${PROJECT_NAME}_fuzz_pipeline PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${PROJECT_NAME}_fuzz_pipeline ${PROJECT_NAME}_core)
    add_test(NAME ${PROJECT_NAME}_fuzz_pipeline
      COMMAND ${PROJECT_NAME}_fuzz_pipeline -max_total_time=20 -rss_limit_mb=1024)
  endif()
endif()

install(TARGETS cbf_closed_loop_trace ${PROJECT_NAME}_core ${PROJECT_NAME}_fcw_envelope
  ${PROJECT_NAME}_print_defaults
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(MW_SANITIZE)
  return()
endif()

# ---- ROS layer (src/ros): the three nodelets, their standalone nodes, the latency benchmark.
add_library(${PROJECT_NAME}_nodelets
  src/ros/clock_probe_nodelet.cpp
  src/ros/controller_nodelet.cpp
  src/ros/estimator_nodelet.cpp
  src/ros/selector_nodelet.cpp)
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_gencfg ${${PROJECT_NAME}_EXPORTED_TARGETS}
  ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_nodelets PRIVATE -Wall -Wextra)

middleway_add_nodelet_node(estimator_node NODELET_TYPE ${PROJECT_NAME}/EstimatorNodelet
  LIBRARY ${PROJECT_NAME}_nodelets NODE_NAME prevailing_speed_estimator)
middleway_add_nodelet_node(selector_node NODELET_TYPE ${PROJECT_NAME}/SelectorNodelet
  LIBRARY ${PROJECT_NAME}_nodelets NODE_NAME speed_selector)
middleway_add_nodelet_node(controller_node NODELET_TYPE ${PROJECT_NAME}/ControllerNodelet
  LIBRARY ${PROJECT_NAME}_nodelets NODE_NAME speed_controller)

# Latency benchmark (built, not run by ctest): benchmark/run_latency_benchmark.sh
add_executable(middleway_latency_benchmark benchmark/latency_benchmark.cpp)
add_dependencies(middleway_latency_benchmark ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(middleway_latency_benchmark ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_nodelets middleway_latency_benchmark
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY cfg config doc launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/plot_cbf_closed_loop.py scripts/plot_fcw_envelope.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Python binding of MiddlewayPipeline: middleway_controller.pipeline, next to the messages in
# devel's python path (and installed there).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set_target_properties(${PROJECT_NAME}_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(${PROJECT_NAME}_pipeline_py MODULE src/py/pipeline_module.cpp)
target_link_libraries(${PROJECT_NAME}_pipeline_py PRIVATE ${PROJECT_NAME}_core pybind11::module)
set_target_properties(${PROJECT_NAME}_pipeline_py PROPERTIES OUTPUT_NAME pipeline PREFIX ""
  SUFFIX ".${Python3_SOABI}${CMAKE_SHARED_MODULE_SUFFIX}" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(TARGETS ${PROJECT_NAME}_pipeline_py LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

# ---- rostests of the ROS layer: replay of the scripted bags through the nodelet manager and,
# the same check, through the standalone nodes; the live pipeline; bad parameters refused.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/scenario_replay.test)
  add_rostest(test/scenario_replay.test ARGS separate:=true rate:=0.5)
  add_rostest(test/radar_rules_replay.test)
  add_rostest(test/live_pipeline.test)
  add_rostest(test/param_refusal.test)
  # Every input's rate and stamp age on /diagnostics (TopicDiagnostic).
  add_rostest(test/topic_diag.test)
  # MiddlewayPipeline (ROS-free, Python binding) equals the nodelet chain, in lockstep, on the
  # committed controller bags (issue 13). The simulator bag runs the same check:
  #   rostest middleway_controller pipeline_equals_nodelets.test bag_name:=sim_controller_replay_wb_0700
  add_rostest(test/pipeline_equals_nodelets.test DEPENDENCIES ${PROJECT_NAME}_pipeline_py)
  add_rostest(test/pipeline_equals_nodelets.test ARGS bag_name:=controller_radar_rules
    DEPENDENCIES ${PROJECT_NAME}_pipeline_py)
  # .cfg and yaml defaults and ranges against the core structs' (print_defaults)
  add_test(NAME ${PROJECT_NAME}_test_defaults
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_defaults.py)
  set_tests_properties(${PROJECT_NAME}_test_defaults PROPERTIES ENVIRONMENT
    "PRINT_DEFAULTS=$<TARGET_FILE:${PROJECT_NAME}_print_defaults>;PYTHONPATH=${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages:/usr/lib/python3/dist-packages")
endif()
