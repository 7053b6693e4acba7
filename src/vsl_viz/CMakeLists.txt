cmake_minimum_required(VERSION 3.16)
project(vsl_viz)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# src/core + include/vsl_viz/core: ROS-free (map frame, gantry table, marker content, palette,
# the parameters' defaults). src/ros: the nodelet. src/tools: vsl_viz_print_defaults.
# src/vsl_viz: the Python package (report, RDS latency analysis). test/: the tests.
#catkin_lint: ignore_once global_var_collision
option(MW_SANITIZE "Build only the ROS-free core and its tests, with ASan + UBSan" OFF)
# gps2vsl: the corridor tables' reader and heading (gps2vsl_core); middleway_controller: the
# mode numbers and names (middleway_controller_core); middleway_common: units, ParamCheck.
set(${PROJECT_NAME}_core_packages gps2vsl middleway_common middleway_controller)
if(MW_SANITIZE)
  set(${PROJECT_NAME}_ros_packages)
else()
  set(${PROJECT_NAME}_ros_packages can_to_ros geometry_msgs nodelet pluginlib roscpp roslib sensor_msgs std_msgs tf2
    tf2_ros visualization_msgs)
endif()
#catkin_lint: ignore_once unsorted_list
find_package(catkin REQUIRED COMPONENTS ${${PROJECT_NAME}_core_packages} ${${PROJECT_NAME}_ros_packages})
find_package(Eigen3 REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib REQUIRED)

catkin_python_setup()

#catkin_lint: ignore_once unsorted_list
catkin_package(INCLUDE_DIRS include LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS ${${PROJECT_NAME}_core_packages} ${${PROJECT_NAME}_ros_packages}
  DEPENDS EIGEN3)

if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The ROS-free cores of gps2vsl (corridor tables, heading) and of the controller (Mode): the
# targets themselves when they are in this workspace; ${pkg_LIBRARIES} would also bring the
# message runtime's libraries into this ROS-free core.
include_directories(include SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${GEOGRAPHICLIB_INCLUDE_DIR})

set(${PROJECT_NAME}_core_deps)
foreach(dep gps2vsl middleway_controller)
  if(TARGET ${dep}_core)
    list(APPEND ${PROJECT_NAME}_core_deps ${dep}_core)
  else()
    list(APPEND ${PROJECT_NAME}_core_deps ${${dep}_LIBRARIES})
  endif()
endforeach()

add_library(${PROJECT_NAME}_core
  src/core/drive_markers_config.cpp src/core/drive_scene.cpp src/core/gantry_table.cpp src/core/local_map_frame.cpp
  src/core/palette.cpp)
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${${PROJECT_NAME}_core_deps} ${GEOGRAPHICLIB_LIBRARY})
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

add_executable(${PROJECT_NAME}_print_defaults src/tools/print_defaults.cpp)
target_link_libraries(${PROJECT_NAME}_print_defaults ${PROJECT_NAME}_core)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test test/test_core.cpp)
  target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core)
  # The corridor's tables are gps2vsl's (src/gps2vsl/data), the one copy in the workspace.
  get_filename_component(VSL_VIZ_CORRIDOR_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../gps2vsl/data" ABSOLUTE)
  target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE GPS2VSL_DATA_DIR="${VSL_VIZ_CORRIDOR_DATA}")
endif()

if(NOT MW_SANITIZE)
  add_library(${PROJECT_NAME}_nodelet src/ros/drive_markers_nodelet.cpp)
  target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})
  target_compile_options(${PROJECT_NAME}_nodelet PRIVATE -Wall -Wextra)
  # The standalone node: rosrun vsl_viz drive_markers_node (exit 1 when the nodelet refuses).
  middleway_add_nodelet_node(drive_markers_node NODELET_TYPE ${PROJECT_NAME}/DriveMarkersNodelet
    LIBRARY ${PROJECT_NAME}_nodelet NODE_NAME drive_markers)

  catkin_install_python(PROGRAMS scripts/report scripts/make_viz_bag scripts/rds_latency
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet ${PROJECT_NAME}_print_defaults
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  # data/rds: the two RDS mornings of rds_latency
  install(DIRECTORY data launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    find_package(roslaunch REQUIRED)
    if(NOT MW_PYTHON)
      set(MW_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python")
    endif()
    set(${PROJECT_NAME}_pyenv "PATH=/usr/sbin:/usr/bin:/sbin:/bin;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig;PYTHONPATH=${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages:/usr/lib/python3/dist-packages;ROS_PACKAGE_PATH=${CMAKE_CURRENT_SOURCE_DIR}/..:/usr/share")
    # The package's launch files resolve (packages, node types, args).
    roslaunch_add_file_check(launch)
    add_rostest(test/drive_markers.test)  # plays bags/viz_scene.bag (middleway_common/bags)
    # Every numeric parameter of the nodelet: NaN, +-Inf, a negative and an out-of-range value
    # each refuse the start (exit 1, the parameter named).
    add_test(NAME ${PROJECT_NAME}_param_refusal
             COMMAND ${CATKIN_ENV} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/param_refusal_test.py
                     --node $<TARGET_FILE:drive_markers_node>)
    set_tests_properties(${PROJECT_NAME}_param_refusal PROPERTIES TIMEOUT 400)
    # pytest under Debian's python (rosbag exists only for /usr/bin/python3).
    foreach(suite report rds_estimators rds_real_data rds_cli cli_properties palette)
      add_test(NAME ${PROJECT_NAME}_${suite}_pytest
        COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_${suite}.py
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(${PROJECT_NAME}_${suite}_pytest PROPERTIES
        ENVIRONMENT "${${PROJECT_NAME}_pyenv};VSL_VIZ_PRINT_DEFAULTS=$<TARGET_FILE:${PROJECT_NAME}_print_defaults>"
        TIMEOUT 600)
    endforeach()
    # The RDS CSV reader under atheris (the venv's, pinned in requirements.txt), 20000 runs
    # (about 25 s); numpy is Debian's.
    add_test(NAME ${PROJECT_NAME}_rds_reader_fuzz
      COMMAND ${MW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz_rds_reader.py -atheris_runs=20000
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${PROJECT_NAME}_rds_reader_fuzz PROPERTIES
      ENVIRONMENT "PYTHONPATH=/usr/lib/python3/dist-packages;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 300)
    # rviz comes up under Xvfb with the replay config and shows the scene (screenshot checked).
    get_filename_component(${PROJECT_NAME}_scene_bag "${CMAKE_CURRENT_SOURCE_DIR}/../middleway_common/bags/viz_scene.bag" ABSOLUTE)
    add_test(NAME ${PROJECT_NAME}_rviz_xvfb
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rviz_xvfb_check.sh
        ${CATKIN_DEVEL_PREFIX} ${${PROJECT_NAME}_scene_bag} ${CMAKE_CURRENT_BINARY_DIR}/rviz_replay.png)
    set_tests_properties(${PROJECT_NAME}_rviz_xvfb PROPERTIES TIMEOUT 300)
    add_test(NAME ${PROJECT_NAME}_rviz_xvfb_live
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/rviz_xvfb_check.sh
        ${CATKIN_DEVEL_PREFIX} ${${PROJECT_NAME}_scene_bag} ${CMAKE_CURRENT_BINARY_DIR}/rviz_live.png
        ${CMAKE_CURRENT_SOURCE_DIR}/rviz/live.rviz)
    set_tests_properties(${PROJECT_NAME}_rviz_xvfb_live PROPERTIES TIMEOUT 300)
  endif()
endif()
