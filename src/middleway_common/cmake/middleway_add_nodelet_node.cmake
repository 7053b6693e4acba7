# middleway_add_nodelet_node(TARGET NODELET_TYPE pkg/Class LIBRARY lib_target [NODE_NAME name])
#
# Makes the standalone node of a nodelet (as marti_common's swri_nodelet_add_node does): a
# generated main that loads the nodelet in its own process, exits 1 when the nodelet refused to
# start (middleway::failStart), and is installed to the package's lib folder (rosrun pkg TARGET).
function(middleway_add_nodelet_node target)
  cmake_parse_arguments(ARG "" "NODELET_TYPE;LIBRARY;NODE_NAME" "" ${ARGN})
  if(NOT ARG_NODELET_TYPE OR NOT ARG_LIBRARY)
    message(FATAL_ERROR "middleway_add_nodelet_node(${target}): NODELET_TYPE and LIBRARY are required")
  endif()
  if(NOT ARG_NODE_NAME)
    set(ARG_NODE_NAME "${target}")
  endif()
  set(MW_NODELET_TYPE "${ARG_NODELET_TYPE}")
  set(MW_NODE_NAME "${ARG_NODE_NAME}")
  set(main "${CMAKE_CURRENT_BINARY_DIR}/${target}_main.cpp")
  configure_file("${middleway_common_CMAKE_DIR}/nodelet_node_main.cpp.in" "${main}" @ONLY)
  add_executable(${target} "${main}")
  # The nodelet is loaded through pluginlib at run time; build its library first.
  add_dependencies(${target} ${ARG_LIBRARY})
  target_include_directories(${target} PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${target} ${catkin_LIBRARIES})
  install(TARGETS ${target} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()
