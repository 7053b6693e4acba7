#!/usr/bin/env python3
"""The receiver's diagnostics run on ROS time: a log replayed at 10x on its own /clock (the
replay.launch setup, use_sim_time) reports every simulated second, with the log's frame rate,
its bad-frame counters as of each report's stamp, and a silence in the log as a timeout.

The log is written here with hand-chosen contents (T0 = 1700000000):
  0-10 s   one frame every 10 ms (100 Hz), among them 10 SPEED frames with a wrong checksum
           at 5.00-5.09 s
  10-13 s  nothing (a silent bus)
  13-20 s  100 Hz again
With the old 1 s wall-clock timer the reports came 10 simulated seconds apart, and the clock
(published only with frames) stopped in the silence, so no timeout could show.

    receiver_simtime_diag_test.py --receiver devel/lib/can_to_ros/can_receiver_node
"""
import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time

from middleway_common.refusal import private_master  # a rosmaster of its own on a free port

T0 = 1700000000.0
RATE = 10.0          # replay speed
FRAME_HZ = 100.0
BAD_AT = [5.0 + 0.01 * k for k in range(10)]
GAP = (10.0, 13.0)
END = 20.0
TIMEOUT_S = 1.0      # the receiver's rx_timeout_s default (ReceiverConfig)
PERIOD_S = 1.0       # diagnostic_updater's default period


def speed_frame(bad_checksum):
    data = [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x12]
    checksum = (sum(data) + 0xB4 + 8) & 0xFF  # Toyota: bytes + id bytes + length
    if bad_checksum:
        checksum = (checksum + 1) & 0xFF
    return "0B4#" + "".join(f"{b:02X}" for b in data + [checksum])


def write_log(path):
    """Returns the stamps (s after T0) of every frame written."""
    stamps, lines = [], []
    n = int(round(END * FRAME_HZ))
    for i in range(1, n + 1):
        t = i / FRAME_HZ
        if GAP[0] < t < GAP[1]:
            continue
        stamps.append(t)
        lines.append(f"({T0 + t:.6f}) can0 123#0011223344556677")
    for t in BAD_AT:
        stamps.append(t + 0.001)
        lines.append(f"({T0 + t + 0.001:.6f}) can0 {speed_frame(True)}")
    order = sorted(range(len(lines)), key=lambda k: stamps[k])
    with open(path, "w") as f:
        f.write("".join(lines[k] + "\n" for k in order))
    return sorted(stamps)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--receiver", required=True)
    a = ap.parse_args()
    with private_master() as env, tempfile.TemporaryDirectory() as d:
        return run(a, env, d)


def run(a, env, tmp):
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

    log = os.path.join(tmp, "drive.candump")
    stamps = write_log(log)
    rospy.init_node("receiver_simtime_diag_test", disable_signals=True)
    statuses, lock = [], threading.Lock()

    def on_diag(arr):
        with lock:
            for st in arr.status:
                if st.name.endswith("CAN receive"):
                    statuses.append((arr.header.stamp.to_sec() - T0, st))

    rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag, queue_size=1000)
    rospy.set_param("/use_sim_time", True)  # as replay.launch with publish_clock
    for k, v in {"source": "candump", "file": log, "rate": RATE, "publish_clock": True,
                 "start_delay_s": 2.0}.items():
        rospy.set_param(f"/can_receiver/{k}", v)
    p = subprocess.Popen([a.receiver, "__name:=can_receiver"], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.time() + 60
        while time.time() < deadline and p.poll() is None:
            with lock:
                if any(st.message.endswith("bad frames or log lines") and t > END - 0.5 for t, st in statuses):
                    break
            time.sleep(0.2)
        time.sleep(1.0)
    finally:
        p.terminate()
        out = p.communicate(timeout=20)[0]
    with lock:
        got = sorted(statuses, key=lambda x: x[0])
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    vals = lambda st: {kv.key: kv.value for kv in st.values}
    on_log = [(t, st) for t, st in got if 0.0 < t <= END + 0.5]
    check(len(on_log) >= 17, f"{len(on_log)} reports in the log's 20 s of sim time (want >= 17: one per "
          f"{PERIOD_S:g} s; the wall timer gave one per {RATE:g} sim s)")
    gaps = [b[0] - a_[0] for a_, b in zip(on_log, on_log[1:])]
    check(bool(gaps) and max(gaps) <= PERIOD_S + 0.15, f"reports at most {PERIOD_S + 0.15:g} sim s apart: "
          f"largest {max(gaps) if gaps else float('nan'):.3f} s")
    # The frame rate between two reports inside the first dense stretch (hand-counted: 100 Hz).
    rates = [float(vals(st)["frame_rate_hz"]) for (t0, _), (t, st) in zip(on_log, on_log[1:])
             if 1.0 <= t0 and t <= 4.8]
    check(bool(rates) and all(abs(r - FRAME_HZ) <= 0.05 * FRAME_HZ for r in rates),
          f"frame_rate_hz {[round(r, 1) for r in rates]} = {FRAME_HZ:g} (5 %) from 1 to 4.8 s")
    # bad_checksum as of each report: the bad frames stamped before it (away from the burst,
    # where the clock's 5 ms throttle could put a frame on either side)
    wrong = []
    for t, st in on_log:
        if any(abs(t - (b + 0.001)) < 0.2 for b in BAD_AT):
            continue
        want = sum(1 for b in BAD_AT if b + 0.001 <= t)
        if int(vals(st)["bad_checksum"]) != want:
            wrong.append((round(t, 2), vals(st)["bad_checksum"], want))
    check(not wrong, f"bad_checksum at every report = the bad frames before its stamp; wrong: {wrong}")
    frames_wrong = []
    for t, st in on_log:
        if t >= END - 0.1:
            continue
        want = sum(1 for s in stamps if s <= t)
        # the reader thread runs ahead of the node's own clock (its /clock comes back through
        # roscpp) by a few frames, more under load: 0.1 s of log
        if abs(int(vals(st)["frames"]) - want) > 10:
            frames_wrong.append((round(t, 2), vals(st)["frames"], want))
    check(not frames_wrong, f"frames at every report = the frames stamped before it (+-10); wrong: {frames_wrong[:5]}")
    silent = [(t, st) for t, st in on_log if st.level == DiagnosticStatus.WARN and st.message.startswith("no frames")]
    first = silent[0][0] if silent else None
    check(first is not None and GAP[0] + TIMEOUT_S < first <= GAP[0] + TIMEOUT_S + PERIOD_S + 0.15,
          f"the silence from {GAP[0]:g} s reported as 'no frames' at {first} s (want in "
          f"({GAP[0] + TIMEOUT_S:g}, {GAP[0] + TIMEOUT_S + PERIOD_S + 0.15:g}])")
    check(all(GAP[0] + TIMEOUT_S < t < GAP[1] + 0.15 for t, _ in silent),
          f"'no frames' only in the silence: {[round(t, 2) for t, _ in silent]}")
    check(all(abs(float(vals(st)["silent_s"]) - (t - GAP[0])) < 0.1 for t, st in silent),
          "silent_s = the report's time since the last frame at 10 s")
    if failures:
        print(out[-3000:], file=sys.stderr)
        for t, st in got:
            print(f"  report at {t:8.3f} s: level {st.level} '{st.message}' "
                  + " ".join(f"{kv.key}={kv.value}" for kv in st.values if kv.key in ("frames", "frame_rate_hz", "silent_s")),
                  file=sys.stderr)
    print(f"{len(got)} CAN receive reports, {len(failures)} failed checks")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
