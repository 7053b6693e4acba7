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
  # Generated bad input for report and rds_latency: exit 2, one line, the output folder kept.
  add_test(NAME vsl_viz_cli_properties
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_cli_properties.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(vsl_viz_cli_properties PROPERTIES
    ENVIRONMENT "PATH=/usr/sbin:/usr/bin:/sbin:/bin;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig;PYTHONPATH=${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages:/usr/lib/python3/dist-packages"
    TIMEOUT 600)
  if(NOT MW_PYTHON)
    set(MW_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python")
  endif()
  # The RDS CSV reader under atheris (the venv's, pinned in requirements.txt), 20000 runs
  # (about 25 s); numpy is Debian's.
  add_test(NAME vsl_viz_rds_reader_fuzz
    COMMAND ${MW_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz_rds_reader.py -atheris_runs=20000
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(vsl_viz_rds_reader_fuzz PROPERTIES
    ENVIRONMENT "PYTHONPATH=/usr/lib/python3/dist-packages;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endif()
