cmake_minimum_required(VERSION 3.16)
project(can_to_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(MW_SANITIZE "Build only the ROS-free core, its gtests and fuzzers under ASan+UBSan" OFF)

# middleway_common: ParamCheck (header-only, for the ROS-free core) and, in the ROS layer,
# ParamReader / failStart and middleway_add_nodelet_node().
set(CAN_TO_ROS_ROS_COMPONENTS "")
if(NOT MW_SANITIZE)
  set(CAN_TO_ROS_ROS_COMPONENTS diagnostic_msgs diagnostic_updater geometry_msgs nodelet pluginlib
      rosbag rosgraph_msgs roscpp)
endif()
find_package(catkin REQUIRED COMPONENTS message_generation middleway_common std_msgs
             ${CAN_TO_ROS_ROS_COMPONENTS})
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_message_files(FILES
  CanFrame.msg VehicleState.msg CruiseState.msg LeadVehicle.msg
  RadarTrack.msg RadarTracks.msg AccelCommand.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES can_to_ros_core
  CATKIN_DEPENDS message_runtime std_msgs middleway_common)

if(MW_SANITIZE)
  set(CAN_TO_ROS_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${CAN_TO_ROS_SAN_FLAGS} -fsanitize=fuzzer-no-link)
  add_link_options(${CAN_TO_ROS_SAN_FLAGS})
endif()

# ---------------------------------------------------------------------------------------------
# The codec, generated from a DBC at build time (scripts/generate_codec.py, cantools).
# The project's DBC; point the build at another one (same message and signal names), e.g.
#   -DCAN_TO_ROS_DBC=<src>/dbc/rav4_tss2_strym_scales.dbc   (strym's REL_SPEED/REL_ACCEL scales)
set(CAN_TO_ROS_DBC "${CMAKE_CURRENT_SOURCE_DIR}/dbc/rav4_tss2.dbc" CACHE FILEPATH
    "DBC the can_to_ros codec (namespace can_to_ros::dbc) is generated from")
set(CAN_TO_ROS_TOPICS "${CMAKE_CURRENT_SOURCE_DIR}/dbc/topics.yaml" CACHE FILEPATH
    "Topic map: which DBC messages feed which ROS topic")
if(NOT MW_PYTHON)
  set(MW_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python")
endif()
if(NOT EXISTS "${MW_PYTHON}")
  message(FATAL_ERROR "can_to_ros: MW_PYTHON (${MW_PYTHON}) does not exist; run scripts/setup.sh "
                      "(it creates the venv with the pinned cantools) or pass -DMW_PYTHON=...")
endif()
set(CAN_TO_ROS_GENERATOR "${CMAKE_CURRENT_SOURCE_DIR}/scripts/generate_codec.py")
set(CAN_TO_ROS_RUNTIME_H "${CMAKE_CURRENT_SOURCE_DIR}/include/can_to_ros/core/codec_runtime.h")
# Generated codec headers go to the devel space's include folder (next to the message headers),
# which catkin puts on every package's include path.
set(CAN_TO_ROS_GEN_INCLUDE "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}")

# can_to_ros_generate_codec(<dbc> <namespace> <header stem> <out var of the .cpp> [TOPICS f] [NON_STRICT])
# Header: generated/include/can_to_ros/dbc/<stem>.h, namespace can_to_ros::<namespace>.
function(can_to_ros_generate_codec dbc ns stem out_var)
  cmake_parse_arguments(G "NON_STRICT" "TOPICS" "" ${ARGN})
  set(h "${CAN_TO_ROS_GEN_INCLUDE}/can_to_ros/dbc/${stem}.h")
  set(c "${CMAKE_CURRENT_BINARY_DIR}/generated/src/${stem}.cpp")
  set(extra "")
  set(deps "${dbc}" "${CAN_TO_ROS_GENERATOR}" "${CAN_TO_ROS_RUNTIME_H}")
  if(G_TOPICS)
    list(APPEND extra --topics "${G_TOPICS}")
    list(APPEND deps "${G_TOPICS}")
  endif()
  if(G_NON_STRICT)
    list(APPEND extra --non-strict)
  endif()
  add_custom_command(
    OUTPUT "${h}" "${c}"
    COMMAND "${MW_PYTHON}" "${CAN_TO_ROS_GENERATOR}" --dbc "${dbc}" --namespace ${ns}
            --out-header "${h}" --out-source "${c}" --include "can_to_ros/dbc/${stem}.h" ${extra}
    DEPENDS ${deps}
    COMMENT "can_to_ros: generating the ${ns} codec from ${dbc}"
    VERBATIM)
  set(${out_var} "${c}" PARENT_SCOPE)
endfunction()

can_to_ros_generate_codec("${CAN_TO_ROS_DBC}" dbc codec CODEC_SRC TOPICS "${CAN_TO_ROS_TOPICS}")
# The bundled alternative (strym's scales), compiled in so `can_decode --dbc` can select it.
can_to_ros_generate_codec("${CMAKE_CURRENT_SOURCE_DIR}/dbc/rav4_tss2_strym_scales.dbc"
                          dbc_strym_scales codec_strym_scales CODEC_ALT_SRC)

include_directories(include ${catkin_INCLUDE_DIRS})

# ---------------------------------------------------------------------------------------------
# ROS-free core (src/core, include/can_to_ros/core; never links roscpp): the codec, log, queue and
# SocketCAN frame sources and sink, replay pacer, vehicle-state assembly, the receiver's and the
# sender's configuration, the ACC_CONTROL gate, allow-list and sender.
add_library(can_to_ros_core
  ${CODEC_SRC} ${CODEC_ALT_SRC}
  src/core/accel_command.cpp
  src/core/accel_command_codec.cpp
  src/core/codec_registry.cpp
  src/core/frame_json.cpp
  src/core/frame_source_factory.cpp
  src/core/log_sources.cpp
  src/core/queue_source.cpp
  src/core/receiver_config.cpp
  src/core/replay_pacer.cpp
  src/core/rx_activity.cpp
  src/core/socketcan.cpp
  src/core/socketcan_source.cpp
  src/core/vehicle_state_assembler.cpp)
# (The core includes no ROS header and links no ROS library; on Debian ROS's headers sit in
# /usr/include anyway, so an include path could not keep them out.)
target_compile_options(can_to_ros_core PRIVATE -Wall -Wextra)
target_compile_definitions(can_to_ros_core PUBLIC CAN_TO_ROS_HAVE_SOCKETCAN)
set_target_properties(can_to_ros_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(can_to_ros_core PUBLIC Threads::Threads PRIVATE nlohmann_json::nlohmann_json)

# can_decode: log -> JSON lines (ROS-free; rosrun can_to_ros can_decode)
add_executable(can_decode src/tools/can_decode.cpp)
target_link_libraries(can_decode can_to_ros_core)
set_target_properties(can_decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

# socketcan_bridge (no ROS): live bus -> JSON lines (kernel stamps), and a tx mode driving the
# ACC_CONTROL sender.
add_executable(socketcan_bridge src/tools/socketcan_bridge.cpp)
target_link_libraries(socketcan_bridge can_to_ros_core nlohmann_json::nlohmann_json)
set_target_properties(socketcan_bridge PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS can_to_ros_core
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS can_decode socketcan_bridge RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Codecs generated only for the tests: the edge-case DBC (Intel, 64-bit, float, multiplexed)
# and, when setup fetched them, the public opendbc TSS2 DBCs (differential test).
can_to_ros_generate_codec("${CMAKE_CURRENT_SOURCE_DIR}/test/data/codec_edge_cases.dbc"
                          edge_dbc edge_cases EDGE_SRC)
set(CAN_TO_ROS_TEST_CODECS ${EDGE_SRC})
set(CAN_TO_ROS_PUBLIC_DBCS "")
if(MW_DBC_CACHE AND EXISTS "${MW_DBC_CACHE}/toyota_tss2_adas.dbc"
   AND EXISTS "${MW_DBC_CACHE}/toyota_nodsu_pt_generated.dbc" AND EXISTS "${MW_DBC_CACHE}/toyota_rav4_2019.dbc")
  can_to_ros_generate_codec("${MW_DBC_CACHE}/toyota_tss2_adas.dbc" opendbc_tss2_adas
                            opendbc_tss2_adas ADAS_SRC)
  can_to_ros_generate_codec("${MW_DBC_CACHE}/toyota_nodsu_pt_generated.dbc" opendbc_nodsu_pt
                            opendbc_nodsu_pt NODSU_SRC NON_STRICT)
  list(APPEND CAN_TO_ROS_TEST_CODECS ${ADAS_SRC} ${NODSU_SRC})
  # strym's RAV4 DBC (the deployment's), which has a real multiplexed message (TRACK_B_1)
  can_to_ros_generate_codec("${MW_DBC_CACHE}/toyota_rav4_2019.dbc" strym_rav4_2019
                            strym_rav4_2019 STRYM_SRC NON_STRICT)
  list(APPEND CAN_TO_ROS_TEST_CODECS ${STRYM_SRC})
  set(CAN_TO_ROS_PUBLIC_DBCS "${MW_DBC_CACHE}/toyota_tss2_adas.dbc"
                             "${MW_DBC_CACHE}/toyota_nodsu_pt_generated.dbc")
  set(CAN_TO_ROS_HAVE_PUBLIC 1)
else()
  message(WARNING "can_to_ros: public DBCs not found in MW_DBC_CACHE='${MW_DBC_CACHE}'; the "
                  "differential test covers only the project's DBCs (scripts/setup.sh fetches them)")
  set(CAN_TO_ROS_HAVE_PUBLIC 0)
endif()
add_library(can_to_ros_test_codecs STATIC ${CAN_TO_ROS_TEST_CODECS} test/test_codecs.cpp)
target_link_libraries(can_to_ros_test_codecs PUBLIC can_to_ros_core)
target_compile_definitions(can_to_ros_test_codecs PUBLIC CAN_TO_ROS_HAVE_PUBLIC=${CAN_TO_ROS_HAVE_PUBLIC})

# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(can_to_ros_codec_test test/codec_test.cpp)
  target_link_libraries(can_to_ros_codec_test can_to_ros_test_codecs gtest_main)
  catkin_add_gtest(can_to_ros_log_sources_test test/log_sources_test.cpp
                   WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(can_to_ros_log_sources_test can_to_ros_core gtest_main)
  catkin_add_gtest(can_to_ros_assembler_test test/vehicle_state_assembler_test.cpp)
  target_link_libraries(can_to_ros_assembler_test can_to_ros_core gtest_main)
  target_compile_definitions(can_to_ros_assembler_test PRIVATE CAN_TO_ROS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  catkin_add_gtest(can_to_ros_rx_activity_test test/rx_activity_test.cpp)
  target_link_libraries(can_to_ros_rx_activity_test can_to_ros_core gtest_main)
  catkin_add_gtest(accel_command_gate_test test/accel_command_gate_test.cpp)
  target_link_libraries(accel_command_gate_test can_to_ros_core)
  # Skips on a kernel without AF_CAN; the qemu test runs it for real (MW_REQUIRE_SOCKETCAN=1).
  catkin_add_gtest(socketcan_test test/socketcan_test.cpp)
  target_link_libraries(socketcan_test can_to_ros_core)

  # Differential test: random frames through the generated C++ and through cantools.
  add_executable(can_to_ros_test_codec_probe test/codec_probe.cpp)
  target_link_libraries(can_to_ros_test_codec_probe can_to_ros_test_codecs)
  set(diff_dbcs --dbc "dbc=${CAN_TO_ROS_DBC}"
      --dbc "dbc_strym_scales=${CMAKE_CURRENT_SOURCE_DIR}/dbc/rav4_tss2_strym_scales.dbc"
      --dbc "edge_dbc=${CMAKE_CURRENT_SOURCE_DIR}/test/data/codec_edge_cases.dbc")
  if(CAN_TO_ROS_HAVE_PUBLIC)
    list(APPEND diff_dbcs --dbc "opendbc_tss2_adas=${MW_DBC_CACHE}/toyota_tss2_adas.dbc"
                          --dbc "opendbc_nodsu_pt=${MW_DBC_CACHE}/toyota_nodsu_pt_generated.dbc"
                          --dbc "strym_rav4_2019=${MW_DBC_CACHE}/toyota_rav4_2019.dbc")
  endif()
  if(NOT CAN_TO_ROS_HAVE_PUBLIC)
    # The differential test must cover opendbc's TSS2 DBCs: without them the suite fails, loudly.
    add_test(NAME can_to_ros_public_dbcs_present
      COMMAND sh -c "echo 'public DBCs missing in MW_DBC_CACHE=${MW_DBC_CACHE}: run scripts/setup.sh (fetch_public_dbcs.py)' >&2; exit 1")
  endif()
  if(CAN_TO_ROS_HAVE_PUBLIC)
    # The committed project DBCs are exactly what compose_project_dbc.py makes from the public ones.
    add_test(NAME can_to_ros_project_dbc_provenance_test
      COMMAND sh -c "d=$(mktemp -d) && '${MW_PYTHON}' '${CMAKE_CURRENT_SOURCE_DIR}/tools/compose_project_dbc.py' --cache '${MW_DBC_CACHE}' --out \"$d\" && diff -u '${CMAKE_CURRENT_SOURCE_DIR}/dbc/rav4_tss2.dbc' \"$d/rav4_tss2.dbc\" && diff -u '${CMAKE_CURRENT_SOURCE_DIR}/dbc/rav4_tss2_strym_scales.dbc' \"$d/rav4_tss2_strym_scales.dbc\"; r=$?; rm -rf \"$d\"; exit $r")
  endif()
  add_test(NAME can_to_ros_differential_test
    COMMAND "${MW_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/test/differential_test.py"
            --probe $<TARGET_FILE:can_to_ros_test_codec_probe> --frames 120000 ${diff_dbcs})
endif()


if(MW_SANITIZE)
  # Under MW_SANITIZE (clang, ASan + UBSan): libFuzzer targets for the frame decoder and each log
  # parser, run by ctest for a bounded time from the seed corpora in fuzz/corpus (copied, so the
  # run never writes into the source tree).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "can_to_ros: MW_SANITIZE needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(CAN_TO_ROS_FUZZ_SECONDS 20 CACHE STRING "Seconds each can_to_ros fuzzer runs under ctest")
  set(_corpus_of_frame_decoder frame)
  set(_corpus_of_candump_parser candump)
  set(_corpus_of_csv_parser csv)
  foreach(target frame_decoder candump_parser csv_parser)
    add_executable(can_to_ros_test_fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(can_to_ros_test_fuzz_${target} can_to_ros_core)
    target_link_options(can_to_ros_test_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus/${target})
    add_test(NAME can_to_ros_fuzz_${target}
      COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
              sh -c "rm -rf '${work}' && mkdir -p '${work}' && cp '${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${_corpus_of_${target}}'/* '${work}'/ && exec '$<TARGET_FILE:can_to_ros_test_fuzz_${target}>' -max_total_time=${CAN_TO_ROS_FUZZ_SECONDS} -max_len=4096 -print_final_stats=1 '${work}'")
  endforeach()
  return()
endif()

# ---------------------------------------------------------------------------------------------
# ROS layer (src/ros, include/can_to_ros/ros): ONE nodelet library with both nodelets
# (nodelets.xml), their standalone nodes, and the tools that touch ROS.

add_library(can_to_ros_nodelets
  src/ros/can_receiver_nodelet.cpp
  src/ros/accel_command_sender_nodelet.cpp)
target_link_libraries(can_to_ros_nodelets can_to_ros_core ${catkin_LIBRARIES})
add_dependencies(can_to_ros_nodelets ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
target_compile_options(can_to_ros_nodelets PRIVATE -Wall -Wextra)

middleway_add_nodelet_node(can_receiver_node NODELET_TYPE can_to_ros/CanReceiverNodelet
                           LIBRARY can_to_ros_nodelets NODE_NAME can_receiver)
middleway_add_nodelet_node(accel_command_sender_node NODELET_TYPE can_to_ros/AccelCommandSenderNodelet
                           LIBRARY can_to_ros_nodelets NODE_NAME accel_command_sender)

# can_to_bag: log -> rosbag
add_executable(can_to_bag src/tools/can_to_bag.cpp)
target_link_libraries(can_to_bag can_to_ros_core ${catkin_LIBRARIES})
add_dependencies(can_to_bag ${PROJECT_NAME}_generate_messages_cpp)

# Receive-path benchmark (built, not run by ctest): test/qemu_socketcan_bench.sh runs it in the
# qemu guest at 10,000 frames/s; it runs the receiver's own receiveFrame() (ros/receive_path.h).
add_executable(socketcan_bench src/tools/socketcan_bench.cpp)
target_link_libraries(socketcan_bench can_to_ros_core ${catkin_LIBRARIES})
add_dependencies(socketcan_bench ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(socketcan_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

# Prints the core config structs' defaults as JSON (the launch-defaults test compares with them).
add_executable(can_to_ros_print_defaults src/tools/print_defaults.cpp)
target_link_libraries(can_to_ros_print_defaults can_to_ros_core nlohmann_json::nlohmann_json)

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
  install(TARGETS can_to_ros_decode_benchmark RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "can_to_ros: libbenchmark-dev not found; the decoder benchmark is not built")
endif()

install(TARGETS can_to_ros_nodelets
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS can_to_bag socketcan_bench can_to_ros_print_defaults
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch dbc data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS bench/compare_cantools.py scripts/fetch_public_dbcs.py
                               scripts/generate_codec.py scripts/make_sample_drive.py
                               tools/compose_project_dbc.py
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# Headers, the generated codec's among them (other packages decode with it).
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
# (the generated codec headers in the devel include folder are installed with the message
# headers by generate_messages)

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

  add_rostest_gtest(accel_command_sender_rostest test/accel_command_sender.test
                    test/accel_command_sender_rostest.cpp)
  target_link_libraries(accel_command_sender_rostest ${catkin_LIBRARIES})
  add_dependencies(accel_command_sender_rostest ${PROJECT_NAME}_generate_messages_cpp
                   accel_command_sender_node can_to_ros_nodelets)
  add_rostest(test/accel_command_sender_simtime.test DEPENDENCIES accel_command_sender_rostest)
  # The sender's inputs on /diagnostics: rates and stamp ages (TopicDiagnostic).
  add_rostest(test/accel_command_topic_diag.test DEPENDENCIES accel_command_sender_node)

  # launch/vehicle.launch (repository root) wired up: nodelets load, missing interfaces reported.
  add_rostest(test/socketcan_vehicle_launch.test)
  add_rostest(test/socketcan_vehicle_launch.test ARGS read_only:=true)
  catkin_install_python(PROGRAMS test/socketcan_vehicle_launch_test.py
                        DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

  # Every numeric parameter of both nodelets: NaN, +Inf, -Inf, a negative and an out-of-range
  # value each refuse the start (exit 1, the parameter named); the sender never sends a frame.
  add_test(NAME can_to_ros_param_refusal_test
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/param_refusal_test.py
            --receiver $<TARGET_FILE:can_receiver_node> --sender $<TARGET_FILE:accel_command_sender_node>)
  set_tests_properties(can_to_ros_param_refusal_test PROPERTIES TIMEOUT 400)

  # The receiver's diagnostics on ROS time: a log replayed at 10x on its own /clock reports every
  # simulated second, with the log's rate, counters and a silence as a timeout.
  add_test(NAME can_to_ros_receiver_simtime_diag_test
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/receiver_simtime_diag_test.py
            --receiver $<TARGET_FILE:can_receiver_node>)
  set_tests_properties(can_to_ros_receiver_simtime_diag_test PROPERTIES TIMEOUT 120)

  # Launch files restate no default differently from the core config structs.
  add_test(NAME can_to_ros_launch_defaults_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/launch_defaults_test.py
            --defaults $<TARGET_FILE:can_to_ros_print_defaults>
            --launch ${CMAKE_CURRENT_SOURCE_DIR}/../../launch/vehicle.launch
            --launch ${CMAKE_CURRENT_SOURCE_DIR}/launch/replay.launch
            --launch ${CMAKE_CURRENT_SOURCE_DIR}/launch/sim.launch)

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
  set_tests_properties(qemu_socketcan_integration PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
