# Decoder throughput benchmark (Google Benchmark). Built, not run by ctest:
# bench/compare_cantools.py runs it next to cantools and prints the ratio.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(can_to_ros_decode_benchmark bench/decode_benchmark.cpp)
  target_link_libraries(can_to_ros_decode_benchmark can_to_ros_core benchmark::benchmark)
  target_compile_definitions(can_to_ros_decode_benchmark PRIVATE
    CAN_TO_ROS_SAMPLE_LOG="${CMAKE_CURRENT_SOURCE_DIR}/data/sample_drive.candump")
  target_compile_options(can_to_ros_decode_benchmark PRIVATE -O3)
  set_target_properties(can_to_ros_decode_benchmark PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "can_to_ros: libbenchmark-dev not found; the decoder benchmark is not built")
endif()
