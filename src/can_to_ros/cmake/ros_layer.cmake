# The ROS layer of can_to_ros (skipped under MW_SANITIZE): the receiver nodelet + node, can_to_bag,
# and the rostest of the nodelet replaying the sample drive.
include_directories(${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)

add_library(can_to_ros_nodelet src/ros/can_receiver_nodelet.cpp)
target_link_libraries(can_to_ros_nodelet can_to_ros_core ${catkin_LIBRARIES})
add_dependencies(can_to_ros_nodelet ${PROJECT_NAME}_generate_messages_cpp)

add_executable(can_receiver_node src/ros/can_receiver_node.cpp)
target_link_libraries(can_receiver_node ${catkin_LIBRARIES})

add_executable(can_to_bag src/tools/can_to_bag.cpp)
target_link_libraries(can_to_bag can_to_ros_core ${catkin_LIBRARIES})
add_dependencies(can_to_bag ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS can_to_ros_core can_to_ros_nodelet
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS can_receiver_node can_to_bag can_decode RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch dbc data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/replay_sample.test)
  add_rostest(test/topic_source.test)
  add_test(NAME can_to_ros_tools_test
           COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/test/test_tools.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/test/test_tools_properties.py
                   -p no:cacheprovider)
  set_tests_properties(can_to_ros_tools_test PROPERTIES ENVIRONMENT
    "CAN_DECODE=$<TARGET_FILE:can_decode>;CAN_TO_BAG=$<TARGET_FILE:can_to_bag>;CAN_TO_ROS_DIR=${CMAKE_CURRENT_SOURCE_DIR};PYTHONPATH=${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages:/usr/lib/python3/dist-packages")
endif()
