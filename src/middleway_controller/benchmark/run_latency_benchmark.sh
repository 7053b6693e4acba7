#!/usr/bin/env bash
# Latency of the middleway pipeline at the car's message rates: nodelets in one manager
# against the same three stages as separate processes (node wrappers), in the same run.
#   bash src/middleway_controller/benchmark/run_latency_benchmark.sh [duration_s]
# Exits 1 when the target (p99 < MW_LATENCY_TARGET_US, default 1000 us, in the manager) is not met.
# Needs a built workspace (bash scripts/build.sh). Starts its own roscore on a free port.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/../../../scripts/env.sh"
set +u; source "$MW_DEVEL_DIR/setup.bash"; set -u
duration="${1:-30}"
port=$(/usr/bin/python3 -m middleway_common.ports)  # outside the ephemeral range (see ports.py)
export ROS_MASTER_URI="http://localhost:$port"
log_dir="$(mktemp -d)"
roscore -p "$port" > "$log_dir/roscore.log" 2>&1 &
core_pid=$!
cleanup() { kill "$launch_pid" 2>/dev/null || true; kill "$core_pid" 2>/dev/null || true; wait 2>/dev/null || true; }
launch_pid=""
trap cleanup EXIT
# wait for the master (a fixed sleep raced roslaunch on a loaded machine: "run_id ... does not match")
for _ in $(seq 60); do rosparam get /run_id > /dev/null 2>&1 && break; sleep 0.5; done
rosparam get /run_id > /dev/null 2>&1 || { echo "roscore did not come up: $log_dir/roscore.log"; exit 1; }
for mode in manager separate; do
  separate=false; [ "$mode" = separate ] && separate=true
  roslaunch middleway_controller middleway.launch separate:=$separate > "$log_dir/launch_$mode.log" 2>&1 &
  launch_pid=$!
  sleep 4
  rosrun middleway_controller middleway_latency_benchmark _duration_s:="$duration" _label:="$mode" \
    | tee -a "$log_dir/results.txt"
  kill "$launch_pid"; wait "$launch_pid" 2>/dev/null || true; launch_pid=""
  sleep 1
done
# Exits non-zero when the target is NOT met (or a configuration produced no result).
target_us="${MW_LATENCY_TARGET_US:-1000}"
/usr/bin/python3 - "$log_dir/results.txt" "$target_us" <<'PY'
import re, sys
p99 = {}
for line in open(sys.argv[1]):
    m = re.match(r"(\S+)\s+cycles\s+\d+\s+pipeline.*p99\s+([\d.]+) us", line)
    if m: p99[m.group(1)] = float(m.group(2))
target = float(sys.argv[2])
if set(p99) != {"manager", "separate"}:
    print("no result for %s: see the logs in %s" % (sorted({"manager", "separate"} - set(p99)), sys.argv[1]))
    sys.exit(1)
met = p99["manager"] < target
print("p99 pipeline latency: manager %.1f us, separate processes %.1f us, ratio separate/manager %.2f; target p99 < %.0f us in the manager: %s"
      % (p99["manager"], p99["separate"], p99["separate"] / p99["manager"], target, "met" if met else "NOT met"))
sys.exit(0 if met else 1)
PY
