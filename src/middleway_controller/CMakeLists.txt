cmake_minimum_required(VERSION 3.16)
project(middleway_controller)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(MW_SANITIZE "build only the ROS-free core, its gtests and fuzzers, with ASan/UBSan" OFF)

if(MW_SANITIZE)
  find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)
else()
  find_package(catkin REQUIRED COMPONENTS message_generation std_msgs roscpp nodelet can_to_ros gps2vsl
    diagnostic_updater dynamic_reconfigure)
endif()

add_message_files(FILES MiddlewayState.msg PrevailingSpeed.msg SpeedSetpoint.msg)
generate_messages(DEPENDENCIES std_msgs)

if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(NOT MW_SANITIZE)
  generate_dynamic_reconfigure_options(cfg/Estimator.cfg cfg/Selector.cfg cfg/Controller.cfg)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES middleway_controller_core
  CATKIN_DEPENDS message_runtime std_msgs can_to_ros gps2vsl)

# ROS-free core: the laws, no roscpp, time as double seconds from message stamps.
add_library(middleway_controller_core
  src/core/prevailing_speed_estimator.cpp
  src/core/speed_selector.cpp
  src/core/speed_ramp.cpp
  src/core/cbf_filter.cpp
  src/core/speed_controller.cpp
  src/core/middleway_pipeline.cpp)
target_include_directories(middleway_controller_core PUBLIC include)
target_compile_options(middleway_controller_core PRIVATE -Wall -Wextra)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(middleway_controller_test_laws test/test_core_laws.cpp)
  target_link_libraries(middleway_controller_test_laws middleway_controller_core)
  catkin_add_gtest(middleway_controller_test_cbf_closed_loop test/test_cbf_closed_loop.cpp)
  target_link_libraries(middleway_controller_test_cbf_closed_loop middleway_controller_core)
  if(MW_SANITIZE)
    add_executable(middleway_controller_fuzz_pipeline test/fuzz_pipeline.cpp)
    target_compile_options(middleway_controller_fuzz_pipeline PRIVATE -fsanitize=fuzzer)
    target_link_options(middleway_controller_fuzz_pipeline PRIVATE -fsanitize=fuzzer)
    target_link_libraries(middleway_controller_fuzz_pipeline middleway_controller_core)
    add_test(NAME middleway_controller_fuzz_pipeline
      COMMAND middleway_controller_fuzz_pipeline -max_total_time=20 -rss_limit_mb=1024)
  endif()
endif()

if(NOT MW_SANITIZE)
  include(cmake/ros_layer.cmake)
  # Python binding of MiddlewayPipeline: middleway_controller.pipeline, next to the messages
  # in devel's python path (and installed there).
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  set_target_properties(middleway_controller_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(middleway_controller_pipeline_py MODULE src/py/pipeline_module.cpp)
  target_link_libraries(middleway_controller_pipeline_py PRIVATE middleway_controller_core pybind11::module)
  set_target_properties(middleway_controller_pipeline_py PROPERTIES OUTPUT_NAME pipeline PREFIX ""
    SUFFIX ".${Python3_SOABI}${CMAKE_SHARED_MODULE_SUFFIX}" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
  install(TARGETS middleway_controller_pipeline_py LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
endif()
