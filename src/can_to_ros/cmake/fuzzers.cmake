# Under MW_SANITIZE (clang, ASan + UBSan): libFuzzer targets for the frame decoder and each log
# parser, run by ctest for a bounded time from the seed corpora in fuzz/corpus (copied, so the
# run never writes into the source tree).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "can_to_ros: MW_SANITIZE needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
endif()
set(CAN_TO_ROS_FUZZ_SECONDS 20 CACHE STRING "Seconds each can_to_ros fuzzer runs under ctest")
foreach(target frame_decoder candump_parser csv_parser)
  add_executable(can_to_ros_fuzz_${target} fuzz/fuzz_${target}.cpp)
  target_link_libraries(can_to_ros_fuzz_${target} can_to_ros_core)
  target_link_options(can_to_ros_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
set(_corpus_of_frame_decoder frame)
set(_corpus_of_candump_parser candump)
set(_corpus_of_csv_parser csv)
foreach(target frame_decoder candump_parser csv_parser)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus/${target})
  add_test(NAME can_to_ros_fuzz_${target}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
            sh -c "rm -rf '${work}' && mkdir -p '${work}' && cp '${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${_corpus_of_${target}}'/* '${work}'/ && exec '$<TARGET_FILE:can_to_ros_fuzz_${target}>' -max_total_time=${CAN_TO_ROS_FUZZ_SECONDS} -max_len=4096 -print_final_stats=1 '${work}'")
endforeach()
