cmake_minimum_required(VERSION 3.16)
project(gps2vsl)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(MW_SANITIZE "build only the ROS-free core, its tests and fuzzers, with ASan/UBSan" OFF)

set(ros_components message_generation std_msgs sensor_msgs)
if(NOT MW_SANITIZE)
  list(APPEND ros_components roscpp roslib nodelet pluginlib diagnostic_updater diagnostic_msgs rosbag)
endif()
find_package(catkin REQUIRED COMPONENTS ${ros_components})
find_package(CURL REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/Geodesic.hpp REQUIRED)

add_message_files(FILES VslState.msg)
generate_messages(DEPENDENCIES std_msgs)

if(MW_SANITIZE)
  set(san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${san})
  add_link_options(-fsanitize=address,undefined)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES gps2vsl_core
  CATKIN_DEPENDS message_runtime std_msgs sensor_msgs)

# ROS-free core: geometry, GPS input, gantry selection, feed parsing and the libcurl client.
add_library(gps2vsl_core
  src/corridor.cpp src/gps_input.cpp src/heading.cpp src/gantry_selector.cpp
  src/vsl_feed.cpp src/feed_client.cpp src/vsl_state_estimator.cpp)
target_include_directories(gps2vsl_core PUBLIC include ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(gps2vsl_core PUBLIC ${GEOGRAPHICLIB_LIBRARY} CURL::libcurl nlohmann_json::nlohmann_json
  Threads::Threads)

target_compile_options(gps2vsl_core PRIVATE -Wall -Wextra)

if(NOT MW_SANITIZE)
  include(cmake/ros_layer.cmake OPTIONAL)
endif()

catkin_install_python(PROGRAMS scripts/vsl_feed_server DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY data launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)

if(CATKIN_ENABLE_TESTING)
  set(gps2vsl_test_defs GPS2VSL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      GPS2VSL_FEED_SERVER="${CMAKE_CURRENT_SOURCE_DIR}/scripts/vsl_feed_server"
      GPS2VSL_TEST_TLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/tls")
  foreach(t corridor heading selector gps_input vsl_feed feed_client)
    catkin_add_gtest(gps2vsl_test_${t} test/test_${t}.cpp)
    target_link_libraries(gps2vsl_test_${t} gps2vsl_core gtest_main)
    target_compile_definitions(gps2vsl_test_${t} PRIVATE ${gps2vsl_test_defs})
  endforeach()
  if(MW_SANITIZE)
    foreach(f feed_parse gps_csv)
      add_executable(gps2vsl_fuzz_${f} test/fuzz_${f}.cpp)
      target_compile_options(gps2vsl_fuzz_${f} PRIVATE -fsanitize=fuzzer)
      target_link_options(gps2vsl_fuzz_${f} PRIVATE -fsanitize=fuzzer)
      target_link_libraries(gps2vsl_fuzz_${f} gps2vsl_core)
      add_test(NAME gps2vsl_fuzz_${f} COMMAND gps2vsl_fuzz_${f} -max_total_time=20 -rss_limit_mb=1024)
    endforeach()
  endif()
endif()

# Benchmarks: built, never run by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT MW_SANITIZE)
  add_executable(gps2vsl_bench_core bench/bench_core.cpp)
  target_link_libraries(gps2vsl_bench_core gps2vsl_core benchmark::benchmark)
  target_compile_definitions(gps2vsl_bench_core PRIVATE GPS2VSL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(gps2vsl_bench_core PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/gps2vsl)
endif()

if(CATKIN_ENABLE_TESTING AND NOT MW_SANITIZE)
  add_test(NAME gps2vsl_pytest_feed_server
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_feed_server.py)
endif()
