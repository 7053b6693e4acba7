# The ROS layer (skipped under MW_SANITIZE): nodelet, node wrapper, the CSV-to-bag tool, rostests.
add_library(gps2vsl_nodelet src/ros/gps2vsl_nodelet.cpp)
target_include_directories(gps2vsl_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(gps2vsl_nodelet gps2vsl_core ${catkin_LIBRARIES})
add_dependencies(gps2vsl_nodelet ${PROJECT_NAME}_generate_messages_cpp)

add_executable(gps2vsl_node src/ros/gps2vsl_node.cpp)
set_target_properties(gps2vsl_node PROPERTIES OUTPUT_NAME gps2vsl)
target_include_directories(gps2vsl_node PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(gps2vsl_node ${catkin_LIBRARIES})

add_executable(gps_csv_to_bag src/ros/gps_csv_to_bag.cpp)
target_include_directories(gps_csv_to_bag PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(gps_csv_to_bag gps2vsl_core ${catkin_LIBRARIES})

install(TARGETS gps2vsl_nodelet gps2vsl_node gps_csv_to_bag
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  foreach(t replay faults)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/gps2vsl_${t}.test)
      add_rostest(test/gps2vsl_${t}.test)
    endif()
  endforeach()
endif()
