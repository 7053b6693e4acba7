#!/usr/bin/env bash
# Sets up (scripts/setup.sh), then runs the main job: the whole middleway stack drives the
# virtual RAV4 westbound through the real I-24 morning of 2024-07-08 (traffic from the
# roadside radar, a derived VSL schedule), headless and faster than real time, and prints the
# summary next to the deployment's field result.
#   bash scripts/demo.sh [--rviz] [--out DIR] [--duration S] [other `drive` options]
# --rviz watches it live (needs a display; without one: xvfb-run -a bash scripts/demo.sh --rviz).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MW_ROOT"
bash scripts/setup.sh
# catkin's setup scripts read unset variables: source them without -u.
set +u; source "$MW_DEVEL_DIR/setup.bash"; set -u
args=("$@")
[[ " ${args[*]-} " == *" --out "* ]] || args+=(--out "$MW_ROOT/out/sim_demo")
exec rosrun middleway_sim demo "${args[@]}"
