#!/usr/bin/env bash
# Builds the workspace with catkin_make (tests included). Extra arguments go to catkin_make.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MW_ROOT"
# catkin snapshots PYTHONPATH from folders that exist at the first configure: create the
# devel python folder first, or rospy nodes under rostest cannot import our messages.
mkdir -p "$MW_BUILD_DIR" "$MW_DEVEL_DIR/lib/python3/dist-packages"
touch "$MW_BUILD_DIR/CATKIN_IGNORE" "$MW_DEVEL_DIR/CATKIN_IGNORE"
[ ! -d "$MW_BUILD_ROOT/install" ] || touch "$MW_BUILD_ROOT/install/CATKIN_IGNORE"
# Always the same catkin_make arguments, never from a sourced shell: a change of arguments
# reconfigures, and a reconfigure from a sourced shell snapshots an empty environment.
args=(--source "$MW_ROOT" --build "$MW_BUILD_DIR" -DCATKIN_DEVEL_PREFIX="$MW_DEVEL_DIR"
      -DCMAKE_INSTALL_PREFIX="$MW_BUILD_ROOT/install"
      -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE="${MW_BUILD_TYPE:-RelWithDebInfo}"
      -DMW_PYTHON="$MW_VENV/bin/python" -DMW_DBC_CACHE="$MW_CACHE/dbc" ${MW_CMAKE_ARGS:-})
jobs="-j$(nproc)"
mw_log "building ($MW_BUILD_DIR)"
# run_catkin TARGET...: catkin_make outside any sourced environment, output to the build log.
# A compiler that crashes (gcc's "internal compiler error", seen once here on a file that
# builds fine every other time) gets one retry; a real compile error fails at once.
run_catkin() {
  local log="$MW_BUILD_ROOT/.build.log" attempt
  for attempt in 1 2; do
    if env -u CMAKE_PREFIX_PATH -u ROS_PACKAGE_PATH -u PYTHONPATH -u LD_LIBRARY_PATH \
         catkin_make "${args[@]}" "$jobs" "$@" >> "$log" 2>&1; then
      return 0
    fi
    if [ "$attempt" = 1 ] && grep -q "internal compiler error" "$log"; then
      mw_log "the compiler crashed (internal compiler error); retrying once"
      sed -i 's/internal compiler error/internal compiler error (retried)/' "$log"
      continue
    fi
    tail -60 "$log"; mw_log "build failed; full log: $log"; return 1
  done
}
: > "$MW_BUILD_ROOT/.build.log"
run_catkin || exit 1
run_catkin tests || exit 1
# MW_INSTALL=1: also install (to $MW_BUILD_ROOT/install) from the same build tree: no recompile.
if [ "${MW_INSTALL:-0}" = 1 ]; then
  # catkin must not find the installed package.xml files as a second copy of each package
  mkdir -p "$MW_BUILD_ROOT/install" && touch "$MW_BUILD_ROOT/install/CATKIN_IGNORE"
  run_catkin install || exit 1
  mw_log "installed ($MW_BUILD_ROOT/install)"
fi
mw_log "build ok"
