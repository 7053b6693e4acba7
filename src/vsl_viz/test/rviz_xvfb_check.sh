#!/usr/bin/env bash
# Starts rviz under Xvfb with an rviz config (default the replay config) from
# launch/replay.launch playing the scene bag, takes a screenshot and fails unless the rviz
# window came up and shows the drive scene.
# usage: rviz_xvfb_check.sh DEVEL_DIR BAG OUT_PNG [RVIZ_CONFIG]
set -euo pipefail
devel=$1 bag=$2 out=$3
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
config="${4:-$here/../rviz/replay.rviz}"
repo="$(cd "$here/../../.." && pwd)"
export PATH=/usr/sbin:/usr/bin:/sbin:/bin:$PATH PYENV_VERSION=system
set +u; source "$devel/setup.bash"; set -u

work="$(mktemp -d)"
xvfb_pid="" launch_pid=""
cleanup() {
  [ -n "$launch_pid" ] && kill -INT "$launch_pid" 2>/dev/null && { for _ in $(seq 50); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.2; done; kill -9 "$launch_pid" 2>/dev/null || true; }
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "rviz_xvfb_check: FAIL: $*" >&2; for f in "$work"/*.log; do echo "--- $f" >&2; tail -30 "$f" >&2; done; exit 1; }

export ROS_HOME="$work/ros" ROS_LOG_DIR="$work/ros_log" ROS_HOSTNAME=localhost
port=$(/usr/bin/python3 -m middleway_common.ports)  # outside the ephemeral range (see ports.py)
export ROS_MASTER_URI="http://localhost:$port"

# A free display: Xvfb picks it and writes its number to fd 3.
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xvfb_pid=$!
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || fail "Xvfb did not start"
export DISPLAY=":$(tr -d '\n' < "$work/display")" LIBGL_ALWAYS_SOFTWARE=1

# The cut-in near the end: the lead highlighted, the CBF panel, gantry 22 with its limit.
roslaunch -p "$port" "$repo/launch/replay.launch" bag:="$bag" start:=41 rate:=0.5 loop:=true rviz_config:="$config" >"$work/launch.log" 2>&1 &
launch_pid=$!

up=""
for _ in $(seq 150); do
  kill -0 "$launch_pid" 2>/dev/null || fail "roslaunch exited"
  if xwininfo -root -tree 2>/dev/null | grep -q 'RViz'; then up=1; break; fi
  sleep 1
done
[ -n "$up" ] || fail "no rviz window within 150 s"
sleep 10  # rviz loads its displays, the bag plays (delay 2 s), markers arrive
xwininfo -root -tree | grep -q 'RViz' || fail "the rviz window went away"
import -window root "$out" || fail "screenshot failed"

# The scene, not an empty or black window: enough colours, and pixels of the palette's
# strong green (faster tracks) and magenta (lead) in the view.
colours=$(convert "$out" -format '%k' info:)
green=$(convert "$out" -fx '(g>0.2 && g>1.5*r && g>1.3*b) ? 1 : 0' -format '%[fx:mean*w*h]' info:)
magenta=$(convert "$out" -fx '(r>0.4 && b>0.3 && g<0.6*min(r,b)) ? 1 : 0' -format '%[fx:mean*w*h]' info:)
echo "rviz_xvfb_check: screenshot $out: $colours colours, $green green and $magenta magenta pixels"
[ "$colours" -gt 300 ] || fail "screenshot has only $colours colours"
awk -v g="$green" -v m="$magenta" 'BEGIN { exit !(g > 200 && m > 50) }' || fail "no tracks or lead in the view"
echo "rviz_xvfb_check: ok"
