#!/usr/bin/env bash
# Sets up (scripts/setup.sh), then runs the whole test suite: catkin_lint, every gtest, rostest
# and script test of the workspace through ctest, the install-space check, then the ROS-free cores again under ASan and
# UBSan (clang) together with the bounded libFuzzer runs. Exits non-zero on any failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MW_ROOT"
bash scripts/setup.sh

jobs=$(nproc)
status=0
mw_log "catkin_lint (warnings and errors) of every package"
"$MW_VENV/bin/catkin_lint" --strict -W1 src || { mw_log "catkin_lint found problems"; status=1; }

mw_log "running the test suite (ctest -j$jobs)"
(cd "$MW_BUILD_DIR" && ctest --output-on-failure -j"$jobs" --timeout 900) || status=1

mw_log "install space: catkin_make install, then launch/vehicle.launch from it"
bash scripts/test_install_space.sh || status=1

mw_log "sanitizer build (clang, ASan + UBSan) of the ROS-free cores, their tests and fuzzers"
san_root="$MW_ROOT/.sanitize"
MW_BUILD_ROOT="$san_root" MW_BUILD_TYPE=Debug \
  MW_CMAKE_ARGS="-DMW_SANITIZE=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++" \
  bash scripts/build.sh || exit 1
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$san_root/build" && ctest --output-on-failure -j"$jobs" --timeout 900) || status=1

if [ "$status" != 0 ]; then mw_log "TESTS FAILED"; else mw_log "all tests passed"; fi
exit "$status"
