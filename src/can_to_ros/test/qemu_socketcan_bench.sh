#!/usr/bin/env bash
# Receive-path benchmark (not a test): boots the qemu guest of the integration test and runs
# socketcan_bench there at 10,000 frames/s, plus the CPU references on the host and in the
# guest, in the same session. usage (from the workspace root, after scripts/build.sh):
#   bash src/can_to_ros/test/qemu_socketcan_bench.sh
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
bin="$root/devel/lib/can_to_ros"
work="$root/build/src/can_to_ros/qemu_socketcan_bench"
echo "host:" >&2
"$bin/socketcan_bench" reference | tee "$root/build/socketcan_bench_host.jsonl"
"$bin/socketcan_bench" syscall-reference | tee -a "$root/build/socketcan_bench_host.jsonl"
echo "guest (qemu, tcg):" >&2
bash "$here/qemu_socketcan_test.sh" "$bin" "$work" "$root/.cache/qemu" qemu_socketcan_bench_guest.sh
