cmake_minimum_required(VERSION 3.16)
project(vsl_viz)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

option(MW_SANITIZE "Build only the ROS-free core and its tests, with ASan + UBSan" OFF)
if(MW_SANITIZE)
  find_package(catkin REQUIRED COMPONENTS gps2vsl)  # gps2vsl_core: the corridor tables' reader
else()
  find_package(catkin REQUIRED COMPONENTS roscpp roslib nodelet pluginlib visualization_msgs sensor_msgs
    geometry_msgs std_msgs tf2 tf2_ros can_to_ros gps2vsl middleway_controller)
endif()
find_package(Eigen3 REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib REQUIRED)

catkin_python_setup()

if(MW_SANITIZE)
  catkin_package(INCLUDE_DIRS include LIBRARIES vsl_viz_core)
else()
  catkin_package(INCLUDE_DIRS include LIBRARIES vsl_viz_core
    CATKIN_DEPENDS roscpp nodelet visualization_msgs sensor_msgs can_to_ros gps2vsl middleway_controller)
endif()

if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ROS-free core: map frame, heading, gantry table, marker content.
add_library(vsl_viz_core
  src/local_map_frame.cpp src/heading_estimator.cpp src/gantry_table.cpp src/drive_scene.cpp)
target_include_directories(vsl_viz_core PUBLIC include ${EIGEN3_INCLUDE_DIR} ${GEOGRAPHICLIB_INCLUDE_DIR}
  ${gps2vsl_INCLUDE_DIRS})
# gps2vsl_core (exported by gps2vsl's catkin_package) parses the gantry table and mile-marker line.
# The target itself when gps2vsl is in this workspace: ${gps2vsl_LIBRARIES} would also bring
# the message runtime's libraries into this ROS-free core.
if(TARGET gps2vsl_core)
  set(vsl_viz_gps2vsl_core gps2vsl_core)
else()
  set(vsl_viz_gps2vsl_core ${gps2vsl_LIBRARIES})
endif()
target_link_libraries(vsl_viz_core PUBLIC ${vsl_viz_gps2vsl_core} ${GEOGRAPHICLIB_LIBRARY})
target_compile_options(vsl_viz_core PRIVATE -Wall -Wextra)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(vsl_viz_core_test test/test_core.cpp)
  target_link_libraries(vsl_viz_core_test vsl_viz_core)
  # The corridor's tables are gps2vsl's (src/gps2vsl/data), the one copy in the workspace.
  get_filename_component(VSL_VIZ_CORRIDOR_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../gps2vsl/data" ABSOLUTE)
  target_compile_definitions(vsl_viz_core_test PRIVATE GPS2VSL_DATA_DIR="${VSL_VIZ_CORRIDOR_DATA}")
endif()

if(NOT MW_SANITIZE)
  include_directories(include ${catkin_INCLUDE_DIRS})
  add_library(vsl_viz_nodelet src/drive_markers_nodelet.cpp)
  target_link_libraries(vsl_viz_nodelet vsl_viz_core ${catkin_LIBRARIES})
  add_dependencies(vsl_viz_nodelet ${catkin_EXPORTED_TARGETS})

  add_executable(drive_markers_node src/drive_markers_node.cpp)
  target_link_libraries(drive_markers_node ${catkin_LIBRARIES})

  catkin_install_python(PROGRAMS scripts/report scripts/make_viz_bag
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS vsl_viz_core vsl_viz_nodelet drive_markers_node
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  install(DIRECTORY data rviz launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    find_package(roslaunch REQUIRED)
    get_filename_component(MW_REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
    # The package's launch files resolve (packages, node types, args). launch/replay.launch lies
    # outside any package, which roslaunch-check cannot handle; vsl_viz_rviz_xvfb launches it.
    roslaunch_add_file_check(launch)
    add_rostest(test/drive_markers.test)  # plays bags/viz_scene.bag of this checkout
    # The post-drive report on the scripted bag (pytest, Debian's python with rosbag).
    add_test(NAME vsl_viz_report_pytest
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_report.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(vsl_viz_report_pytest PROPERTIES
      ENVIRONMENT "MW_VIZ_BAG=${MW_REPO_ROOT}/bags/viz_scene.bag;PYTHONPATH=${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages:${CMAKE_CURRENT_SOURCE_DIR}/src:/usr/lib/python3/dist-packages;PATH=/usr/sbin:/usr/bin:/sbin:/bin")
    # rviz comes up under Xvfb with the replay config and shows the scene (screenshot checked).
    add_test(NAME vsl_viz_rviz_xvfb
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rviz_xvfb_check.sh
        ${CATKIN_DEVEL_PREFIX} ${MW_REPO_ROOT}/bags/viz_scene.bag ${CMAKE_CURRENT_BINARY_DIR}/rviz_replay.png)
    set_tests_properties(vsl_viz_rviz_xvfb PROPERTIES TIMEOUT 300)
    add_test(NAME vsl_viz_rviz_xvfb_live
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rviz_xvfb_check.sh
        ${CATKIN_DEVEL_PREFIX} ${MW_REPO_ROOT}/bags/viz_scene.bag ${CMAKE_CURRENT_BINARY_DIR}/rviz_live.png
        ${CMAKE_CURRENT_SOURCE_DIR}/rviz/live.rviz)
    set_tests_properties(vsl_viz_rviz_xvfb_live PROPERTIES TIMEOUT 300)
  endif()
endif()

# The roadside-radar latency analysis (issue: why on-board sensing) keeps its targets apart.
include(cmake/rds_latency.cmake OPTIONAL)
