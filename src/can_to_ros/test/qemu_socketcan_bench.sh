#!/usr/bin/env bash
# Receive-path benchmark (not a test): boots the qemu guest of the integration test and runs
# socketcan_bench there at 10,000 frames/s, plus the CPU references on the host and in the
# guest, in the same session. Every run is appended to build/socketcan_bench_results.jsonl.
# usage (from the workspace root, after scripts/build.sh):
#   bash src/can_to_ros/test/qemu_socketcan_bench.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
bin="$root/devel/lib/can_to_ros"
work="$root/build/src/can_to_ros/qemu_socketcan_bench"
results="$root/build/socketcan_bench_results.jsonl"
run="$(date -u +%FT%TZ) load=$(cut -d' ' -f1 /proc/loadavg)"
{
  echo "{\"run\":\"$run\",\"where\":\"host\"}"
  "$bin/socketcan_bench" reference
  "$bin/socketcan_bench" syscall-reference
} | tee -a "$results"
bash "$here/qemu_socketcan_test.sh" "$bin" "$work" "$root/.cache/qemu" qemu_socketcan_bench_guest.sh 2>/dev/null
{ echo "{\"run\":\"$run\",\"where\":\"qemu guest (tcg)\"}"; cat "$work/out/bench.jsonl"; } | tee -a "$results"
