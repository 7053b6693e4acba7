#!/bin/bash
# Runs inside the qemu guest (chrooted into the host's root, read-only; $3 is writable).
# usage: qemu_socketcan_guest.sh <bin_dir> <test_dir> <out_dir>
set -u
bin="$1"; tdir="$2"; out="$3"
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
now() { date +%s.%N; }
# Waits (up to 20 s) until file $1 contains $2: the listener is up before anything is sent.
wait_for() { for _ in $(seq 100); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.2; done; echo "timeout waiting for $2 in $1"; return 1; }
# candump has no ready signal: send a sentinel 0x7FF until it shows up in the log.
wait_candump() { for _ in $(seq 50); do cansend vcan0 7FF#00; sleep 0.2; grep -q ' 7FF#' "$1" && return 0; done; return 1; }
step() { echo "[guest $(date +%T.%N | cut -c1-12)] $*"; }

step "kernel $(uname -r)"
for i in 0 1 2 3; do ip link add vcan$i type vcan && ip link set vcan$i up || { echo "vcan$i failed"; exit 1; }; done
ip -br link | grep vcan

# 1. The SocketCAN gtests for real (a missing interface is a failure here).
step "socketcan_test"
MW_REQUIRE_SOCKETCAN=1 MW_SOCKETCAN_IFACE=vcan2 MW_SOCKETCAN_IFACE2=vcan3 "$bin/socketcan_test" \
  --gtest_output=xml:"$out/socketcan_test.xml" > "$out/socketcan_test.log" 2>&1
echo $? > "$out/socketcan_test.rc"
tail -3 "$out/socketcan_test.log"

# 2. Receive: two buses from one process each, cansend in, interface down/up on vcan0.
step "rx"
"$bin/socketcan_bridge" rx --iface vcan0 --bus 0 --duration 60 > "$out/rx0.jsonl" 2> "$out/rx0.err" &
rx0=$!
"$bin/socketcan_bridge" rx --iface vcan1 --bus 1 --ids 0x180,0x190 --duration 60 > "$out/rx1.jsonl" 2> "$out/rx1.err" &
rx1=$!
wait_for "$out/rx0.jsonl" '"receiving on vcan0"' && wait_for "$out/rx1.jsonl" '"receiving on vcan1"'
{
  echo "before $(now)"
  # Payloads encoded with cantools from dbc/rav4_tss2.dbc, Toyota checksum in the last byte.
  cansend vcan0 0B4#000000000022603E       # SPEED 88.0 km/h
  cansend vcan0 1D2#300000000000808B       # PCM_CRUISE active, state 8, gas released
  cansend vcan0 0B4#000000000022603F       # SPEED with a wrong checksum
  cansend vcan0 18DAF110#0102              # extended id
  cansend vcan1 180#002130FC4003C1DA       # TRACK_A_0 42.48 m, -1.2 m, +1.5 m/s, valid
  cansend vcan1 123#DEADBEEF               # not in vcan1's kernel filter
  cansend vcan1 190#00005000000000E9       # TRACK_B_0 score 80
  echo "after $(now)"
  ip link set vcan0 down
  echo "down $(now)"
  sleep 1
  ip link set vcan0 up
  echo "up $(now)"
  # After the interface came back (the source reopens within its back-off, <= 1 s):
  # one frame every 0.5 s for 3 s, some of which must arrive.
  for i in 1 2 3 4 5 6; do sleep 0.5; cansend vcan0 3BC#000000000000000$i; done
  echo "resent $(now)"
} > "$out/rx_events.txt"
sleep 0.5
kill -TERM $rx0 $rx1   # the bridges stop cleanly and print their summaries
wait $rx0 $rx1
step "rx done"

# 3. Transmit: the scripted drive through the gate onto vcan0, candump listening; an
#    id not on the allow-list tried every tick; vcan0 down and up in the middle.
step "tx"
candump -D -L vcan0 > "$out/candump_tx.log" 2> "$out/candump_tx.err" &
cd=$!
wait_candump "$out/candump_tx.log" || echo "candump not ready"
(sleep 3.4; echo "down $(now)"; ip link set vcan0 down; sleep 0.3; ip link set vcan0 up; echo "up $(now)") \
  > "$out/tx_events.txt" &
flap=$!
"$bin/socketcan_bridge" tx --iface vcan0 --script "$tdir/qemu_socketcan_tx.script" \
  --forbidden-id 0x2E4 > "$out/tx.jsonl" 2> "$out/tx.err"
echo $? > "$out/tx.rc"
wait $flap
sleep 0.3
kill $cd; wait $cd 2>/dev/null

# 4. Read-only: the same drive, nothing may reach the bus.
step "read-only"
candump -D -L vcan0 > "$out/candump_ro.log" 2>/dev/null &
cd=$!
wait_candump "$out/candump_ro.log" || echo "candump not ready"
printf '0 cruise 1\n0 accel 1.0\n2.0 end\n' > /run/ro.script
"$bin/socketcan_bridge" tx --iface vcan0 --script /run/ro.script --read-only > "$out/tx_ro.jsonl" 2> "$out/tx_ro.err"
sleep 0.3
kill $cd; wait $cd 2>/dev/null
step "done"
