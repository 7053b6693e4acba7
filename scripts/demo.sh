#!/usr/bin/env bash
# Sets up (scripts/setup.sh), then runs the main job. For now: decode the bundled sample
# drive log into a bag with can_to_bag and print the bag's summary.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MW_ROOT"
bash scripts/setup.sh
# catkin's setup scripts read unset variables: source them without -u.
set +u; source "$MW_DEVEL_DIR/setup.bash"; set -u
out="${1:-$MW_ROOT/out}"
mkdir -p "$out"
rosrun can_to_ros can_to_bag "$MW_ROOT/src/can_to_ros/data/sample_drive.candump" "$out/sample_drive.bag"
rosbag info "$out/sample_drive.bag"
