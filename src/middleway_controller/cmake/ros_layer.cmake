# The ROS layer: nodelets, node wrappers, rostests and the latency benchmark.
include_directories(include ${catkin_INCLUDE_DIRS})

add_library(middleway_controller_nodelets
  src/ros/estimator_nodelet.cpp
  src/ros/selector_nodelet.cpp
  src/ros/controller_nodelet.cpp)
add_dependencies(middleway_controller_nodelets ${PROJECT_NAME}_gencfg ${${PROJECT_NAME}_EXPORTED_TARGETS}
  ${catkin_EXPORTED_TARGETS})
target_link_libraries(middleway_controller_nodelets middleway_controller_core ${catkin_LIBRARIES})
target_compile_options(middleway_controller_nodelets PRIVATE -Wall -Wextra)

foreach(stage estimator selector controller)
  if(stage STREQUAL "estimator")
    set(type "middleway_controller/EstimatorNodelet")
    set(name "prevailing_speed_estimator")
  elseif(stage STREQUAL "selector")
    set(type "middleway_controller/SelectorNodelet")
    set(name "speed_selector")
  else()
    set(type "middleway_controller/ControllerNodelet")
    set(name "speed_controller")
  endif()
  add_executable(${stage}_node src/ros/nodelet_node.cpp)
  target_compile_definitions(${stage}_node PRIVATE MW_NODELET_TYPE="${type}" MW_NODE_NAME="${name}")
  target_link_libraries(${stage}_node ${catkin_LIBRARIES})
endforeach()

install(TARGETS middleway_controller_core middleway_controller_nodelets estimator_node selector_node controller_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

include(cmake/ros_tests.cmake OPTIONAL)

# Latency benchmark (built, not run by ctest): benchmark/run_latency_benchmark.sh
add_executable(middleway_latency_benchmark benchmark/latency_benchmark.cpp)
add_dependencies(middleway_latency_benchmark ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(middleway_latency_benchmark ${catkin_LIBRARIES})

# Closed-loop trace for the README's CBF figure (scripts/plot_cbf_closed_loop.py)
add_executable(cbf_closed_loop_trace tools/cbf_closed_loop_trace.cpp)
target_link_libraries(cbf_closed_loop_trace middleway_controller_core)
