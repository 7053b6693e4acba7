#!/bin/bash
# The receive-path benchmark inside the qemu guest (see qemu_socketcan_bench.sh).
# usage: qemu_socketcan_bench_guest.sh <bin_dir> <test_dir> <out_dir>
bin="$1"; out="$3"
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
ip link add vcan0 type vcan && ip link set vcan0 up
"$bin/socketcan_bench" reference > "$out/bench.jsonl"
for rate in ${MW_BENCH_RATES:-10000}; do
  "$bin/socketcan_bench" bus --iface vcan0 --rate "$rate" --seconds 10 >> "$out/bench.jsonl"
done
cat "$out/bench.jsonl"
