#!/usr/bin/env python3
"""Checks what the qemu guest recorded (qemu_socketcan_guest.sh): exits 1 with the reasons."""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

out = Path(sys.argv[1])
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def jsonl(name):
    return [json.loads(line) for line in (out / name).read_text().splitlines() if line.strip()]


def events(name):
    ev = {}
    for line in (out / name).read_text().splitlines():
        k, v = line.split()
        ev[k] = float(v)
    return ev


def toyota_checksum_ok(can_id, data):
    return (len(data) + (can_id & 0xFF) + (can_id >> 8) + sum(data[:-1])) & 0xFF == data[-1]


# 1. gtests in the guest
rc = (out / "socketcan_test.rc").read_text().strip()
check(rc == "0", f"socketcan_test passed in the guest (rc {rc})")
suite = ET.parse(out / "socketcan_test.xml").getroot()
skipped = [c.get("name") for c in suite.iter("testcase") if c.find("skipped") is not None]
ran = [c.get("name") for c in suite.iter("testcase")]
check(len(ran) >= 11 and not skipped, f"all {len(ran)} SocketCAN gtests ran, none skipped ({skipped})")

# 2. receive
ev = events("rx_events.txt")
rx0 = jsonl("rx0.jsonl")
rx1 = jsonl("rx1.jsonl")
f0 = [r for r in rx0 if "id" in r]
f1 = [r for r in rx1 if "id" in r]
by_id = {}
for r in f0:
    by_id.setdefault(r["id"], r)
speed = by_id.get(0xB4, {})
check(speed.get("data") == "000000000022603E" and speed.get("name") == "SPEED"
      and abs(speed["signals"]["SPEED"] - 88.0) < 1e-9 and speed.get("checksum_ok") is True,
      f"SPEED decoded from vcan0: 88.0 km/h, checksum ok ({speed})")
pcm = by_id.get(0x1D2, {})
check(pcm.get("name") == "PCM_CRUISE" and pcm["signals"].get("CRUISE_STATE") == 8
      and pcm["signals"].get("CRUISE_ACTIVE") in (1, True), f"PCM_CRUISE decoded: {pcm.get('signals')}")
bad = [r for r in f0 if r["id"] == 0xB4 and r["data"].endswith("3F")]
check(len(bad) == 1 and bad[0].get("checksum_ok") is False, f"wrong checksum reported: {bad}")
check(0x18DAF110 in by_id and by_id[0x18DAF110]["ext"], "extended id received")
for r in f0[:4]:
    check(ev["before"] - 0.01 <= r["t"] <= ev["after"] + 0.01,
          f"0x{r['id']:X} kernel stamp {r['t']:.6f} within the cansend window")
check(all(r["bus"] == 0 for r in f0) and all(r["bus"] == 1 for r in f1), "bus index per interface")
check([r["id"] for r in f1] == [0x180, 0x190], f"vcan1 kernel filter passed only 0x180, 0x190: {[hex(r['id']) for r in f1]}")
ta = f1[0] if f1 else {}
check(ta.get("name") == "TRACK_A_0" and abs(ta["signals"]["LONG_DIST"] - 42.48) < 1e-6
      and abs(ta["signals"]["LAT_DIST"] + 1.2) < 1e-6 and abs(ta["signals"]["REL_SPEED"] - 1.5) < 1e-6,
      f"TRACK_A_0 decoded on the radar bus: {ta.get('signals')}")
after_up = [r for r in f0 if r["id"] == 0x3BC]
check(len(after_up) >= 3 and all(r["t"] > ev["up"] for r in after_up),
      f"{len(after_up)} of 6 frames received after vcan0 went down and came back up")
statuses = [r["status"] for r in rx0 if r.get("event") == "status"]
check(any("down" in s for s in statuses), f"rx status reported the interface down: {statuses}")
check(statuses and statuses[-1].startswith("receiving"), "rx status back to receiving")
summary0 = [r for r in rx0 if r.get("event") == "summary"][0]["counters"]
check(summary0["disconnects"] >= 1 and summary0["opens"] >= 2, f"rx reconnected: {summary0}")
check(summary0["unstamped"] == 0, "every received frame carried a kernel stamp")

# 3. transmit
tx = jsonl("tx.jsonl")
ticks = [r for r in tx if "reason" in r]
summary = [r for r in tx if r.get("event") == "summary"][0]
check((out / "tx.rc").read_text().strip() == "0", "socketcan_bridge tx exit 0")
dump = []
for line in (out / "candump_tx.log").read_text().splitlines():
    parts = line.split()
    if len(parts) < 3:
        continue
    t = float(parts[0].strip("()"))
    can_id, data = parts[2].split("#")
    if int(can_id, 16) == 0x7FF:  # the guest's readiness sentinel, sent before the sender starts
        continue
    dump.append((t, int(can_id, 16), bytes.fromhex(data)))
ids = {d[1] for d in dump}
check(ids == {0x343}, f"only ACC_CONTROL 0x343 on the bus: {sorted(hex(i) for i in ids)}")
check(0x2E4 not in ids and summary["refused"] == summary["forbidden_attempts"] == summary["ticks"],
      f"forbidden 0x2E4 never on the bus, every attempt refused ({summary['refused']}/{summary['forbidden_attempts']})")
check(all(toyota_checksum_ok(i, d) for _, i, d in dump), f"Toyota checksum right on all {len(dump)} frames")
sent = [r for r in ticks if r["sent"]]
# The flap splits the drive in two: the frames written before vcan0 went down and those after
# it came back. write() accepting a frame does not deliver it: the one frame still queued when
# the interface goes down is dropped by the kernel (seen once in ~12 runs), so only the last
# frame before the failed writes may be missing; everything else must match in order.
tx_ticks = [r for r in ticks if r["transmit"]]
failed = [i for i, r in enumerate(tx_ticks) if not r["sent"]]
check(bool(failed) and failed == list(range(failed[0], failed[-1] + 1)),
      f"the sender's writes failed in one run while vcan0 was down ({len(failed)} ticks)")
if failed:
    sent_pre = [r["data"] for r in tx_ticks[:failed[0]]]
    sent_post = [r["data"] for r in tx_ticks[failed[-1] + 1:]]
    split = max(range(1, len(dump)), key=lambda i: dump[i][0] - dump[i - 1][0])  # the down gap
    seen_pre = [d[2].hex().upper() for d in dump[:split]]
    seen_post = [d[2].hex().upper() for d in dump[split:]]
    check(seen_post == sent_post,
          f"after the interface came back candump saw exactly the {len(sent_post)} frames sent, in order")
    check(seen_pre in (sent_pre, sent_pre[:-1]),
          f"before it went down candump saw the {len(sent_pre)} frames sent, in order, "
          f"but for at most the last one in flight ({len(seen_pre)} seen)")
duration = ticks[-1]["t"] - ticks[0]["t"]
rate = (len(ticks) - 1) / duration
check(29.0 <= rate <= 31.0, f"tick rate {rate:.2f} Hz (30 Hz)")
gaps = sorted(b[0] - a[0] for a, b in zip(dump, dump[1:]))
median_gap = gaps[len(gaps) // 2]
check(abs(median_gap - 1 / 30) < 0.005, f"median interval on the bus {median_gap * 1000:.1f} ms (33.3 ms)")


def raw(hexdata):
    v = int(hexdata[:4], 16)
    return v - 0x10000 if v & 0x8000 else v


def window(t0, t1):
    return [r for r in ticks if t0 + 0.1 <= r["t"] <= t1 - 0.1]


NEUTRAL = "0000430000000091"
expect = [  # (t0, t1, reason, raw accel or None for neutral)
    (0.0, 1.0, "not_engaged", None), (1.0, 2.0, "engage_hold", 0), (2.0, 3.0, "active", 2000),
    (3.0, 4.0, "active", -3500), (4.0, 4.5, "active", -1250), (4.5, 5.0, "command_not_finite", None),
    (5.0, 5.5, "command_stale", None), (5.5, 6.0, "active", 500), (6.2, 6.5, "command_stale", None),
    (6.5, 7.0, "not_engaged", None)]
for t0, t1, reason, want in expect:
    w = window(t0, t1)
    ok = bool(w) and all(r["reason"] == reason for r in w)
    if want is None:
        ok = ok and all(r["data"] == NEUTRAL and not r["actuate"] for r in w)
    else:
        ok = ok and all(raw(r["data"]) == want and r["actuate"] for r in w)
    check(ok, f"{t0:.1f}-{t1:.1f} s: {reason}, accel raw {want if want is not None else 'neutral'} ({len(w)} ticks)")
check(all(r["clamped"] for r in window(2.0, 4.0)), "5.0 and -9.0 m/s^2 were clamped to +2.0 / -3.5")
tev = events("tx_events.txt")
sk = summary["sink"]
check(sk["other_errors"] + sk["not_connected"] >= 1 and sk["opens"] >= 2, f"sink saw the interface down and reopened: {sk}")
resumed = [d for d in dump if d[0] > tev["up"] + 0.5]
check(len(resumed) > 30, f"{len(resumed)} frames on the bus after the interface came back up")

# 4. read-only
ro = jsonl("tx_ro.jsonl")
ro_ticks = [r for r in ro if "reason" in r]
ro_dump = [l for l in (out / "candump_ro.log").read_text().splitlines() if l.strip() and " 7FF#" not in l]
check(len(ro_ticks) > 40 and all(r["reason"] == "read_only" and not r["sent"] for r in ro_ticks),
      f"read-only: {len(ro_ticks)} ticks, none transmitted")
check(not ro_dump, f"read-only: nothing on the bus ({len(ro_dump)} frames)")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all qemu SocketCAN checks passed")
