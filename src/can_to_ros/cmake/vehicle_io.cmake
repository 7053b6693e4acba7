# The car side of can_to_ros: SocketCAN source/sink, the ACC_CONTROL command gate and sender,
# their nodelet, the ROS-free socketcan_bridge tool, their tests and the receive benchmark.
# Included at the end of src/can_to_ros/CMakeLists.txt.

# SocketCAN source/sink join the ROS-free core, so that makeFrameSource() (the receiver's
# factory) has its "socketcan" branch.
target_sources(can_to_ros_core PRIVATE src/socketcan.cpp src/socketcan_source.cpp)
target_compile_definitions(can_to_ros_core PUBLIC CAN_TO_ROS_HAVE_SOCKETCAN)

# The ACC_CONTROL gate, allow-list, sender and encoder (ROS-free).
add_library(can_to_ros_vehicle_io
  src/accel_command.cpp
  src/accel_command_codec.cpp)
target_include_directories(can_to_ros_vehicle_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(can_to_ros_vehicle_io PUBLIC cxx_std_17)
target_link_libraries(can_to_ros_vehicle_io PUBLIC can_to_ros_core)
set_target_properties(can_to_ros_vehicle_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# socketcan_bridge: live bus -> JSON lines (kernel stamps), and a tx mode driving the gate.
find_package(nlohmann_json 3 REQUIRED)
add_executable(socketcan_bridge src/socketcan_bridge.cpp)
target_link_libraries(socketcan_bridge can_to_ros_vehicle_io nlohmann_json::nlohmann_json)
set_target_properties(socketcan_bridge PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(accel_command_gate_test test/accel_command_gate_test.cpp)
  target_link_libraries(accel_command_gate_test can_to_ros_vehicle_io)
  # Skips on a kernel without AF_CAN; the qemu test runs it for real (MW_REQUIRE_SOCKETCAN=1).
  catkin_add_gtest(socketcan_test test/socketcan_test.cpp)
  target_link_libraries(socketcan_test can_to_ros_vehicle_io)
endif()

if(CATKIN_ENABLE_TESTING AND NOT MW_SANITIZE)
  # Boots Debian's kernel under qemu with vcan and runs the binaries above there; the kernel
  # and busybox .debs are fetched once into the project's cache (next to the DBC cache).
  if(MW_DBC_CACHE)
    get_filename_component(_mw_cache_root "${MW_DBC_CACHE}" DIRECTORY)
    set(MW_QEMU_CACHE "${_mw_cache_root}/qemu" CACHE PATH "Debian kernel + busybox for the qemu test")
  else()
    set(MW_QEMU_CACHE "${CMAKE_BINARY_DIR}/qemu_cache" CACHE PATH "Debian kernel + busybox for the qemu test")
  endif()
  add_test(NAME qemu_socketcan_integration
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/qemu_socketcan_test.sh
      ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}
      ${CMAKE_CURRENT_BINARY_DIR}/qemu_socketcan ${MW_QEMU_CACHE})
  set_tests_properties(qemu_socketcan_integration PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# ROS layer: the ACC_CONTROL sender nodelet and its node wrapper.
if(NOT MW_SANITIZE)
  find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib diagnostic_updater
               diagnostic_msgs std_msgs)
  add_library(can_to_ros_accel_command_nodelet src/accel_command_sender_nodelet.cpp)
  target_include_directories(can_to_ros_accel_command_nodelet PRIVATE
    ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(can_to_ros_accel_command_nodelet can_to_ros_vehicle_io ${catkin_LIBRARIES})
  add_dependencies(can_to_ros_accel_command_nodelet ${PROJECT_NAME}_generate_messages_cpp)
  set_target_properties(can_to_ros_accel_command_nodelet PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_LIB_DESTINATION})

  add_executable(accel_command_sender_node src/accel_command_sender_node.cpp)
  target_include_directories(accel_command_sender_node PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(accel_command_sender_node ${catkin_LIBRARIES})
  set_target_properties(accel_command_sender_node PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

  install(TARGETS can_to_ros_accel_command_nodelet can_to_ros_vehicle_io
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(TARGETS accel_command_sender_node socketcan_bridge
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  install(FILES accel_command_nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING AND NOT MW_SANITIZE)
  find_package(rostest REQUIRED)
  add_rostest_gtest(accel_command_sender_rostest test/accel_command_sender.test
                    test/accel_command_sender_rostest.cpp)
  target_include_directories(accel_command_sender_rostest PRIVATE
    ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(accel_command_sender_rostest ${catkin_LIBRARIES})
  add_dependencies(accel_command_sender_rostest ${PROJECT_NAME}_generate_messages_cpp
                   accel_command_sender_node can_to_ros_accel_command_nodelet)
  add_rostest(test/accel_command_sender_simtime.test DEPENDENCIES accel_command_sender_rostest)
endif()

if(CATKIN_ENABLE_TESTING AND NOT MW_SANITIZE)
  # launch/vehicle.launch (repository root) wired up: nodelets load, missing interfaces reported.
  add_rostest(test/socketcan_vehicle_launch.test)
  add_rostest(test/socketcan_vehicle_launch.test ARGS read_only:=true)
  catkin_install_python(PROGRAMS test/socketcan_vehicle_launch_test.py
                        DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(NOT MW_SANITIZE)
  # Receive-path benchmark (built, not run by ctest): test/qemu_socketcan_bench.sh runs it in
  # the qemu guest at 10,000 frames/s; see README_vehicle_io.md.
  add_executable(socketcan_bench src/socketcan_bench.cpp)
  target_include_directories(socketcan_bench PRIVATE
    ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(socketcan_bench can_to_ros_core ${catkin_LIBRARIES})
  add_dependencies(socketcan_bench ${PROJECT_NAME}_generate_messages_cpp)
  set_target_properties(socketcan_bench PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
