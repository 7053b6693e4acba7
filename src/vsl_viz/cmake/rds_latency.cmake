# The roadside-radar (RDS) latency analysis: `rosrun vsl_viz rds_latency ...` and its tests.
# Included by vsl_viz/CMakeLists.txt after catkin_package().

catkin_install_python(PROGRAMS scripts/rds_latency
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY data/rds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/data)

if(CATKIN_ENABLE_TESTING AND NOT MW_SANITIZE)
  # pytest under Debian's python (rosbag exists only for /usr/bin/python3); each test file
  # finds the package's sources and data relative to itself.
  foreach(suite estimators real_data cli)
    add_test(NAME vsl_viz_rds_latency_${suite}
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/test/test_rds_${suite}.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(vsl_viz_rds_latency_${suite} PROPERTIES
      ENVIRONMENT "PATH=/usr/sbin:/usr/bin:/sbin:/bin;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig"
      TIMEOUT 600)
  endforeach()
endif()
