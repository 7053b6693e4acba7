cmake_minimum_required(VERSION 3.16)
project(middleway_sumo)

# Python package (core: corridor, network, radar, run loop, metrics; ros: package paths) and
# the command-line tools. SUMO and Ray come from the project venv (requirements.txt).
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS tools/study tools/station_fit tools/benchmark
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_nosetests(test/test_study.py TIMEOUT 240)
endif()
