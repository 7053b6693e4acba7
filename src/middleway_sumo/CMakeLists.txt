cmake_minimum_required(VERSION 3.16)
project(middleway_sumo)

# Python package (core: corridor, network, radar, run loop, metrics; ros: package paths) and
# the command-line tools. SUMO and Ray come from the project venv (requirements.txt).
find_package(catkin REQUIRED COMPONENTS middleway_controller middleway_sim)
catkin_python_setup()
catkin_package()

#catkin_lint: ignore_once cmake_unused_option
option(MW_SANITIZE "the workspace's sanitizer build (scripts/test.sh)" OFF)

# The per-step work of a run in C++ (core/sumo_fleet.h): libsumo's C++ API (libsumocpp and its
# headers, from the venv's eclipse-sumo wheel: the same SUMO build as the Python libsumo) and
# middleway_sim's fleet, with its Python binding middleway_sumo.sumo_fleet. Not in the
# sanitizer build, which builds no Python bindings.
if(NOT MW_SANITIZE)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT MW_PYTHON)
    message(FATAL_ERROR "middleway_sumo: MW_PYTHON (the project venv's python) is not set: build with scripts/build.sh")
  endif()
  execute_process(COMMAND ${MW_PYTHON} -c "import os, sumo; print(os.path.dirname(sumo.__file__))"
                  OUTPUT_VARIABLE MW_SUMO_HOME OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE mw_sumo_rc ERROR_QUIET)
  if(NOT mw_sumo_rc EQUAL 0)
    message(FATAL_ERROR "middleway_sumo: eclipse-sumo is not installed in ${MW_PYTHON}'s venv: run scripts/setup.sh")
  endif()
  find_package(SUMO CONFIG REQUIRED PATHS ${MW_SUMO_HOME}/cmake NO_DEFAULT_PATH)
  find_package(ZLIB REQUIRED)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  include_directories(include)
  include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
  add_library(${PROJECT_NAME}_core src/core/sumo_fleet.cpp)
  # Of the catkin libraries only the fleet's own (fleet, radar model, controller core): not
  # middleway_sim's core, whose Debian libcurl/OpenLDAP (through gps2vsl) must not share this
  # module's link group with the copies bundled with libsumocpp (their exit handlers crash).
  set(mw_fleet_libraries "")
  foreach(lib ${catkin_LIBRARIES})
    # targets in this workspace, library paths from another one
    if(lib MATCHES "(^|/lib)middleway_sim_(fleet|radar)(\\.so)?$|(^|/lib)middleway_controller_core(\\.so)?$")
      list(APPEND mw_fleet_libraries ${lib})
    endif()
  endforeach()
  list(LENGTH mw_fleet_libraries mw_n)
  if(NOT mw_n EQUAL 3)
    message(FATAL_ERROR "middleway_sumo: expected the fleet, radar and controller core libraries among ${catkin_LIBRARIES}, found: ${mw_fleet_libraries}")
  endif()
  target_link_libraries(${PROJECT_NAME}_core PUBLIC ${mw_fleet_libraries} SUMO::libsumocpp ZLIB::ZLIB)
  target_link_options(${PROJECT_NAME}_core PRIVATE -Wl,--no-undefined)
  target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)
  set_target_properties(${PROJECT_NAME}_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_library(${PROJECT_NAME}_py MODULE src/py/sumo_fleet_module.cpp)
  target_link_libraries(${PROJECT_NAME}_py PRIVATE ${PROJECT_NAME}_core pybind11::module)
  set_target_properties(${PROJECT_NAME}_py PROPERTIES OUTPUT_NAME sumo_fleet PREFIX ""
    SUFFIX ".${Python3_SOABI}${CMAKE_SHARED_MODULE_SUFFIX}" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
  # The issue's SUMO-alone reference road, stepped in turns with the corridor by the benchmark
  # (core/reference_road.py): libsumo alone, no fleet.
  add_executable(reference_road_stepper src/tools/reference_road_stepper.cpp)
  target_link_libraries(reference_road_stepper PRIVATE SUMO::libsumocpp)
  target_compile_options(reference_road_stepper PRIVATE -Wall -Wextra)
  # Installed, all three find libsumocpp in the venv (the install space's setup.bash puts only its
  # own lib folder on the library path).
  get_target_property(mw_sumocpp SUMO::libsumocpp IMPORTED_LOCATION_RELEASE)
  get_filename_component(mw_sumocpp_dir "${mw_sumocpp}" DIRECTORY)
  set_target_properties(${PROJECT_NAME}_core ${PROJECT_NAME}_py reference_road_stepper PROPERTIES
    INSTALL_RPATH "${mw_sumocpp_dir}")
  install(TARGETS ${PROJECT_NAME}_core
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  install(TARGETS ${PROJECT_NAME}_py LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
  install(TARGETS reference_road_stepper RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

catkin_install_python(PROGRAMS tools/study tools/station_fit tools/benchmark tools/plot_study tools/string_scenario tools/collisions
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# End-to-end tests on a short window (test/test_study.py; ~90 s on 2 cores). Not in the sanitizer
# build (MW_SANITIZE): it builds no ROS layer, so no pipeline binding for the runs.
if(CATKIN_ENABLE_TESTING AND NOT MW_SANITIZE)
  add_test(NAME ${PROJECT_NAME}_test_study
    COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_study.py)
  set_tests_properties(${PROJECT_NAME}_test_study PROPERTIES TIMEOUT 400)
  # The morning's queue appears at p = 0 on a short stretch around its head (test/test_speed_field.py).
  add_test(NAME ${PROJECT_NAME}_test_speed_field
    COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_speed_field.py)
  set_tests_properties(${PROJECT_NAME}_test_speed_field PROPERTIES TIMEOUT 300)
  # The capacity drop at the queue head: the fitted time gap, read back from SUMO (test/test_capacity_drop.py).
  add_test(NAME ${PROJECT_NAME}_test_capacity_drop
    COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_capacity_drop.py)
  set_tests_properties(${PROJECT_NAME}_test_capacity_drop PROPERTIES TIMEOUT 300)
  # The road's initial state: every vehicle can stop behind the one ahead (test/test_initial_state.py).
  add_test(NAME ${PROJECT_NAME}_test_initial_state
    COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_initial_state.py)
  set_tests_properties(${PROJECT_NAME}_test_initial_state PROPERTIES TIMEOUT 300)
  # How the run reads SUMO leaves the controlled vehicles' run unchanged (test/test_run_reading.py).
  add_test(NAME ${PROJECT_NAME}_test_run_reading
    COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_run_reading.py)
  set_tests_properties(${PROJECT_NAME}_test_run_reading PROPERTIES TIMEOUT 300)
endif()
