cmake_minimum_required(VERSION 3.16)
project(middleway_sumo)

# Python package (core: corridor, network, radar, run loop, metrics; ros: package paths) and
# the command-line tools. SUMO and Ray come from the project venv (requirements.txt).
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS tools/study tools/station_fit tools/benchmark tools/plot_study tools/string_scenario tools/collisions
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# End-to-end tests on a short window (test/test_study.py; ~90 s on 2 cores). Not in the sanitizer
# build (MW_SANITIZE): it builds no ROS layer, so no pipeline binding for the runs.
#catkin_lint: ignore_once cmake_unused_option
option(MW_SANITIZE "the workspace's sanitizer build (scripts/test.sh)" OFF)
if(CATKIN_ENABLE_TESTING AND NOT MW_SANITIZE)
  add_test(NAME ${PROJECT_NAME}_test_study
    COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_study.py)
  set_tests_properties(${PROJECT_NAME}_test_study PROPERTIES TIMEOUT 400)
  # The morning's queue appears at p = 0 on a short stretch around its head (test/test_speed_field.py).
  add_test(NAME ${PROJECT_NAME}_test_speed_field
    COMMAND ${CATKIN_ENV} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_speed_field.py)
  set_tests_properties(${PROJECT_NAME}_test_speed_field PROPERTIES TIMEOUT 300)
endif()
