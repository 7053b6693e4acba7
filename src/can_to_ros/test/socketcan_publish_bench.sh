#!/usr/bin/env bash
# The ROS half of the receive path at 10,000 frames/s, on the host (not a test): a private
# roscore, socketcan_bench publish (assemble + publish as the receiver does) and a subscriber
# process, once recording every frame (car/can/rx) and once as a controller (car/state only).
# Appends to build/socketcan_bench_results.jsonl. usage: bash src/can_to_ros/test/socketcan_publish_bench.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
source "$root/scripts/env.sh"
bin="$root/devel/lib/can_to_ros"
results="$root/build/socketcan_bench_results.jsonl"
port=$(PYTHONPATH="$root/src/middleway_common/src" /usr/bin/python3 -m middleway_common.ports)  # outside the ephemeral range
export ROS_MASTER_URI=http://localhost:$port
roscore -p "$port" > "$root/build/socketcan_publish_bench_roscore.log" 2>&1 &
core=$!
trap 'kill $core 2>/dev/null; wait $core 2>/dev/null || true' EXIT
sleep 3
echo "{\"run\":\"$(date -u +%FT%TZ) load=$(cut -d' ' -f1 /proc/loadavg)\",\"where\":\"host, roscpp publish\"}" | tee -a "$results"
for t in rx state; do
  "$bin/socketcan_bench" subscribe --topic $t --seconds 14 > "$root/build/socketcan_sub_$t.json" &
  sub=$!
  "$bin/socketcan_bench" publish --rate 10000 --seconds 10 --wait-for $t | tee -a "$results"
  wait $sub
  tee -a "$results" < "$root/build/socketcan_sub_$t.json"
done
