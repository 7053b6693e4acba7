cmake_minimum_required(VERSION 3.16)
project(gps2vsl)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
#catkin_lint: ignore_once global_var_collision
# (MW_SANITIZE is the workspace's one switch for the sanitizer build, the same in every package)
option(MW_SANITIZE "build only the ROS-free core, its tests and fuzzers, with ASan/UBSan" OFF)

set(ros_components message_generation std_msgs sensor_msgs middleway_common)
if(NOT MW_SANITIZE)
  list(APPEND ros_components roscpp roslib nodelet pluginlib diagnostic_updater diagnostic_msgs rosbag)
endif()
list(SORT ros_components)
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
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS message_runtime middleway_common sensor_msgs std_msgs)

# ---- ROS-free core (src/core, include/gps2vsl/core): geometry, GPS input, heading, gantry
# selection, feed parsing, the libcurl client and the node's configuration with its rules.
add_library(${PROJECT_NAME}_core
  src/core/corridor.cpp src/core/feed_client.cpp src/core/gantry_selector.cpp src/core/gps_input.cpp
  src/core/heading.cpp src/core/node_config.cpp src/core/vsl_feed.cpp src/core/vsl_state_estimator.cpp)
# Users of the core (vsl_viz, middleway_sim link the target) need units.h and GeographicLib's
# headers, which the core's own headers include.
# (The ROS layer's ${catkin_INCLUDE_DIRS} has middleway_common's too: not a mistake.)
#catkin_lint: ignore_once external_interface_path
#catkin_lint: ignore duplicate_include_path[pkg=middleway_common]
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${middleway_common_INCLUDE_DIRS} ${GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${GEOGRAPHICLIB_LIBRARY} CURL::libcurl nlohmann_json::nlohmann_json
  Threads::Threads)
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

# ---- Tools (src/tools).
add_executable(${PROJECT_NAME}_print_defaults src/tools/print_defaults.cpp)
target_link_libraries(${PROJECT_NAME}_print_defaults ${PROJECT_NAME}_core)

if(NOT MW_SANITIZE)
  # ---- ROS layer (src/ros): the nodelet, its standalone node.
  # VslState's float64 constants are not constexpr in gencpp's header; the ROS layer
  # static_asserts the values written in the .msg against middleway_common/units.h.
  file(STRINGS msg/VslState.msg vsl_state_constants REGEX "^float64 [A-Z_]+ *= *[0-9.]+")
  set(msg_constant_defs "")
  foreach(line ${vsl_state_constants})
    string(REGEX REPLACE "^float64 ([A-Z_]+) *= *([0-9.]+).*" "GPS2VSL_MSG_\\1=\\2" def "${line}")
    list(APPEND msg_constant_defs "${def}")
  endforeach()

  add_library(${PROJECT_NAME}_nodelet src/ros/${PROJECT_NAME}_nodelet.cpp)
  target_include_directories(${PROJECT_NAME}_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_nodelet PRIVATE ${msg_constant_defs})
  target_compile_options(${PROJECT_NAME}_nodelet PRIVATE -Wall -Wextra)
  add_dependencies(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_generate_messages_cpp)

  # `rosrun gps2vsl gps2vsl`: the nodelet alone in its own process (exits 1 on a refused start).
  middleway_add_nodelet_node(${PROJECT_NAME}_node NODELET_TYPE ${PROJECT_NAME}/Gps2VslNodelet LIBRARY ${PROJECT_NAME}_nodelet
    NODE_NAME ${PROJECT_NAME})
  set_target_properties(${PROJECT_NAME}_node PROPERTIES OUTPUT_NAME ${PROJECT_NAME})

  add_executable(gps_csv_to_bag src/tools/gps_csv_to_bag.cpp)
  target_include_directories(gps_csv_to_bag PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(gps_csv_to_bag ${PROJECT_NAME}_core ${catkin_LIBRARIES})

  install(TARGETS ${PROJECT_NAME}_nodelet
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS gps_csv_to_bag RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
endif()

# ---- Install: the core library and headers (other packages link them), tools, the feed
# server, launch files and the corridor data the node loads.
install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(TARGETS ${PROJECT_NAME}_print_defaults RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/vsl_feed_server scripts/derive_data.py scripts/derive_schedule.py
  scripts/make_gps_track_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY data launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- Tests (test/). Fuzzers and benchmarks are for the source tree, never installed.
#catkin_lint: ignore uninstalled_target[target~gps2vsl_(fuzz_.*|bench_core)]
if(CATKIN_ENABLE_TESTING)
  set(test_defs GPS2VSL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      GPS2VSL_FEED_SERVER="${CMAKE_CURRENT_SOURCE_DIR}/scripts/vsl_feed_server"
      GPS2VSL_TEST_TLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/tls")
  foreach(t corridor heading selector gps_input vsl_feed feed_client)
    catkin_add_gtest(${PROJECT_NAME}_test_${t} test/test_${t}.cpp)
    target_link_libraries(${PROJECT_NAME}_test_${t} ${PROJECT_NAME}_core gtest_main)
    target_compile_definitions(${PROJECT_NAME}_test_${t} PRIVATE ${test_defs})
  endforeach()
  if(MW_SANITIZE)
    foreach(f feed_parse gps_csv)
      add_executable(${PROJECT_NAME}_fuzz_${f} test/fuzz_${f}.cpp)
      target_compile_options(${PROJECT_NAME}_fuzz_${f} PRIVATE -fsanitize=fuzzer)
      target_link_options(${PROJECT_NAME}_fuzz_${f} PRIVATE -fsanitize=fuzzer)
      target_link_libraries(${PROJECT_NAME}_fuzz_${f} ${PROJECT_NAME}_core)
      add_test(NAME ${PROJECT_NAME}_fuzz_${f} COMMAND ${PROJECT_NAME}_fuzz_${f} -max_total_time=20 -rss_limit_mb=1024)
    endforeach()
  else()
    find_package(rostest REQUIRED)
    add_rostest(test/${PROJECT_NAME}_replay.test)
    add_rostest(test/${PROJECT_NAME}_faults.test)
    add_rostest(test/${PROJECT_NAME}_topic_diag.test)
    add_test(NAME ${PROJECT_NAME}_pytest_feed_server
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_feed_server.py)
    # launch/gps2vsl_params.yaml against NodeConfig's defaults.
    add_test(NAME ${PROJECT_NAME}_pytest_defaults
      COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_defaults.py)
    set_tests_properties(${PROJECT_NAME}_pytest_defaults PROPERTIES
      ENVIRONMENT "GPS2VSL_PRINT_DEFAULTS=$<TARGET_FILE:${PROJECT_NAME}_print_defaults>")
    # The standalone node refuses every bad parameter value (own rosmaster on a free port).
    add_test(NAME ${PROJECT_NAME}_pytest_params
      COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_params.py)
    set_tests_properties(${PROJECT_NAME}_pytest_params PROPERTIES
      ENVIRONMENT "GPS2VSL_NODE=$<TARGET_FILE:${PROJECT_NAME}_node>")
  endif()
endif()

# ---- Benchmarks (bench/): built, never run by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND AND NOT MW_SANITIZE)
  add_executable(${PROJECT_NAME}_bench_core bench/bench_core.cpp)
  target_link_libraries(${PROJECT_NAME}_bench_core ${PROJECT_NAME}_core benchmark::benchmark)
  target_compile_definitions(${PROJECT_NAME}_bench_core PRIVATE GPS2VSL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  set_target_properties(${PROJECT_NAME}_bench_core PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
endif()
