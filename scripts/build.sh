#!/usr/bin/env bash
# Builds the workspace with catkin_make (tests included). Extra arguments go to catkin_make.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MW_ROOT"
# catkin snapshots PYTHONPATH from folders that exist at the first configure: create the
# devel python folder first, or rospy nodes under rostest cannot import our messages.
mkdir -p "$MW_BUILD_DIR" "$MW_DEVEL_DIR/lib/python3/dist-packages"
touch "$MW_BUILD_DIR/CATKIN_IGNORE" "$MW_DEVEL_DIR/CATKIN_IGNORE"
# Always the same catkin_make arguments, never from a sourced shell: a change of arguments
# reconfigures, and a reconfigure from a sourced shell snapshots an empty environment.
args=(--source "$MW_ROOT" --build "$MW_BUILD_DIR" -DCATKIN_DEVEL_PREFIX="$MW_DEVEL_DIR"
      -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE="${MW_BUILD_TYPE:-RelWithDebInfo}"
      -DMW_PYTHON="$MW_VENV/bin/python" -DMW_DBC_CACHE="$MW_CACHE/dbc" ${MW_CMAKE_ARGS:-})
jobs="-j$(nproc)"
mw_log "building ($MW_BUILD_DIR)"
env -u CMAKE_PREFIX_PATH -u ROS_PACKAGE_PATH -u PYTHONPATH -u LD_LIBRARY_PATH \
  catkin_make "${args[@]}" "$jobs" "$@" > "$MW_BUILD_ROOT/.build.log" 2>&1 || {
  tail -60 "$MW_BUILD_ROOT/.build.log"; mw_log "build failed; full log: $MW_BUILD_ROOT/.build.log"; exit 1; }
env -u CMAKE_PREFIX_PATH -u ROS_PACKAGE_PATH -u PYTHONPATH -u LD_LIBRARY_PATH \
  catkin_make "${args[@]}" "$jobs" tests >> "$MW_BUILD_ROOT/.build.log" 2>&1 || {
  tail -60 "$MW_BUILD_ROOT/.build.log"; mw_log "building tests failed; full log: $MW_BUILD_ROOT/.build.log"; exit 1; }
mw_log "build ok"
