cmake_minimum_required(VERSION 3.16)
project(can_to_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(MW_SANITIZE "Build only the ROS-free core, its gtests and fuzzers under ASan+UBSan" OFF)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)
if(NOT MW_SANITIZE)
  find_package(catkin REQUIRED COMPONENTS message_generation std_msgs roscpp nodelet rosbag
               diagnostic_updater rosgraph_msgs geometry_msgs pluginlib)
endif()

add_message_files(FILES
  CanFrame.msg VehicleState.msg CruiseState.msg LeadVehicle.msg
  RadarTrack.msg RadarTracks.msg AccelCommand.msg)
generate_messages(DEPENDENCIES std_msgs)

# Generated codec headers (below) live in the build tree; other packages get them through catkin.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
catkin_package(
  INCLUDE_DIRS include ${CMAKE_CURRENT_BINARY_DIR}/generated/include
  LIBRARIES can_to_ros_core
  CATKIN_DEPENDS message_runtime std_msgs)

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
set(CAN_TO_ROS_RUNTIME_H "${CMAKE_CURRENT_SOURCE_DIR}/include/can_to_ros/codec_runtime.h")
set(CAN_TO_ROS_GEN_INCLUDE "${CMAKE_CURRENT_BINARY_DIR}/generated/include")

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

# ---------------------------------------------------------------------------------------------
# ROS-free core: codec, log and queue frame sources, replay pacer, vehicle-state assembly.
add_library(can_to_ros_core
  ${CODEC_SRC} ${CODEC_ALT_SRC}
  src/core/log_sources.cpp
  src/core/queue_source.cpp
  src/core/replay_pacer.cpp
  src/core/vehicle_state_assembler.cpp
  src/core/frame_json.cpp
  src/core/codec_registry.cpp
  src/core/frame_source_factory.cpp)
target_include_directories(can_to_ros_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CAN_TO_ROS_GEN_INCLUDE})
target_compile_options(can_to_ros_core PRIVATE -Wall -Wextra)
set_target_properties(can_to_ros_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_package(Threads REQUIRED)
target_link_libraries(can_to_ros_core PUBLIC Threads::Threads)

# can_decode: log -> JSON lines (ROS-free; rosrun can_to_ros can_decode)
add_executable(can_decode src/tools/can_decode.cpp)
target_link_libraries(can_decode can_to_ros_core)
set_target_properties(can_decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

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

  # Differential test: random frames through the generated C++ and through cantools.
  add_executable(can_to_ros_codec_probe test/codec_probe.cpp)
  target_link_libraries(can_to_ros_codec_probe can_to_ros_test_codecs)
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
            --probe $<TARGET_FILE:can_to_ros_codec_probe> --frames 120000 ${diff_dbcs})
endif()

if(MW_SANITIZE)
  include(cmake/fuzzers.cmake OPTIONAL)
else()
  include(cmake/ros_layer.cmake)
  include(cmake/benchmark.cmake)
endif()

# SocketCAN source/sink and the ACC_CONTROL sender keep their targets in their own file.
include(cmake/vehicle_io.cmake OPTIONAL)
