cmake_minimum_required(VERSION 3.16)
project(middleway_common)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(MW_SANITIZE "build only the ROS-free parts, with ASan/UBSan" OFF)

if(MW_SANITIZE)
  find_package(catkin REQUIRED)
else()
  find_package(catkin REQUIRED COMPONENTS roscpp nodelet roslib pluginlib)
endif()
catkin_python_setup()

# The ROS layer (parameter reader, failStart, paths) is not built in the sanitizer build.
if(MW_SANITIZE)
  set(mw_common_libraries "")
  set(mw_common_depends "")
else()
  set(mw_common_libraries middleway_common_ros)
  set(mw_common_depends roscpp nodelet roslib pluginlib)
endif()
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${mw_common_libraries}
  CATKIN_DEPENDS ${mw_common_depends}
  CFG_EXTRAS middleway_common-extras.cmake)

if(MW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(NOT MW_SANITIZE)
  # ROS layer: the parameter reader and failStart.
  include_directories(include SYSTEM ${catkin_INCLUDE_DIRS})
  add_library(middleway_common_ros src/paths.cpp src/ros_params.cpp)
  target_link_libraries(middleway_common_ros ${catkin_LIBRARIES})
  target_compile_options(middleway_common_ros PRIVATE -Wall -Wextra)
  install(TARGETS middleway_common_ros
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
endif()

install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES cmake/middleway_add_nodelet_node.cmake cmake/nodelet_node_main.cpp.in DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/cmake)
# The workspace's launch/ and bags/ (symlinks here in the source tree) as real folders.
# install(DIRECTORY) would copy the symlinks themselves: install what they point to.
get_filename_component(mw_launch_dir "${PROJECT_SOURCE_DIR}/launch" REALPATH)
get_filename_component(mw_bags_dir "${PROJECT_SOURCE_DIR}/bags" REALPATH)
#catkin_lint: ignore_once external_directory
install(DIRECTORY ${mw_launch_dir}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/launch)
#catkin_lint: ignore_once external_directory
install(DIRECTORY ${mw_bags_dir}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bags
  FILES_MATCHING PATTERN "*.bag" PATTERN "README.md")

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(middleway_common_test_param_check test/test_param_check.cpp)
  target_include_directories(middleway_common_test_param_check PRIVATE include)
  target_link_libraries(middleway_common_test_param_check gtest_main)
  if(NOT MW_SANITIZE)
    add_test(NAME middleway_common_test_python
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_defaults_check.py
        ${PROJECT_SOURCE_DIR}/test/test_ports.py)
    set_tests_properties(middleway_common_test_python PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/src")
    # The nodelet node function and the parameter reader, end to end (test-only nodelet).
    add_library(middleway_common_param_probe test/param_probe_nodelet.cpp)
    target_link_libraries(middleway_common_param_probe middleway_common_ros ${catkin_LIBRARIES})
    set(middleway_common_CMAKE_DIR "${PROJECT_SOURCE_DIR}/cmake")
    include(cmake/middleway_add_nodelet_node.cmake)
    middleway_add_nodelet_node(middleway_common_param_probe_node
      NODELET_TYPE middleway_common/ParamProbeNodelet LIBRARY middleway_common_param_probe)
    target_link_libraries(middleway_common_param_probe_node middleway_common_ros)
    install(TARGETS middleway_common_param_probe
      ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
      LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
    install(FILES test/param_probe_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test)
    add_test(NAME middleway_common_test_param_probe
      COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_param_probe.py)
    set_tests_properties(middleway_common_test_param_probe PROPERTIES
      ENVIRONMENT "MW_PARAM_PROBE_NODE=$<TARGET_FILE:middleway_common_param_probe_node>")
  endif()
endif()
