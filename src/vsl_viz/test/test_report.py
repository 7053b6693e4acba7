"""pytest of `rosrun vsl_viz report`: mode shares by both rules that follow from the bag
(hand-made bags with known durations, and a bag the C++ stack recorded, counted here from its
raw inputs), the warnings, plots, progress, and clear errors (exit 2) for bags it cannot use.
Runs with /usr/bin/python3 (rosbag)."""
import bisect
import csv
import math
import os
import subprocess
import sys

import pytest
import rosbag
import rospy
from middleway_common.paths import bag_path
from middleway_controller.msg import MiddlewayState
from std_msgs.msg import String

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT = os.path.join(HERE, "..", "scripts", "report")
SCENE_BAG = bag_path("viz_scene.bag")
# Recorded from the C++ stack in closed loop with the simulator (bags/README.md): every mode.
STACK_BAG = bag_path("sim_controller_replay_wb_0700.bag")
T0 = 1700000000.0
MPS_PER_MPH = 1609.344 / 3600.0  # the international mile, by hand


def run_report(bag, out):
    return subprocess.run([sys.executable, REPORT, str(bag), "--out", str(out)], capture_output=True, text=True,
                          env=dict(os.environ), timeout=120)


def shares(out):
    with open(os.path.join(out, "mode_shares.csv")) as f:
        return {r["mode"]: (float(r["seconds"]), float(r["share_of_engaged"])) for r in csv.DictReader(f)}


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def shares_csv(path, key):
    with open(path) as f:
        return {r[key]: (float(r["seconds"]), float(r["share_of_engaged"])) for r in csv.DictReader(f)}


V_LIMIT_MPS = 55 * MPS_PER_MPH  # 24.587 m/s


def write_schedule_bag(path, schedule, rate_hz=10.0):
    """schedule: (start_s, end_s, mode, engaged[, v_ego_mps[, fcw/hold_back flags]]); one
    MiddlewayState per 1/rate_hz in each. v_ego defaults to the 55 mph limit."""
    with rosbag.Bag(str(path), "w") as bag:
        for row in schedule:
            start, end, mode, engaged = row[:4]
            v_ego = row[4] if len(row) > 4 else V_LIMIT_MPS
            flags = row[5] if len(row) > 5 else ""
            n = int(round((end - start) * rate_hz))
            for i in range(n):
                t = T0 + start + i / rate_hz
                s = MiddlewayState(mode=mode, engaged=engaged, v_ego_mps=v_ego, v_pr_mps=28.0, v_pr_valid=True,
                                   v_vsl_mps=V_LIMIT_MPS if mode in (2, 3, 4) else math.nan,
                                   vsl_valid=mode in (2, 3, 4), v_des_mps=25.0, v_offset_mps=4.0)
                s.mode_name = ["Disengaged", "Normal", "VSL", "Middleway", "CBF"][mode]
                if "fcw" in flags:
                    s.fcw, s.fcw_reason = True, "barrier demand below the car's authority"
                if "hold" in flags:
                    s.hold_back, s.hold_back_reason = True, "lead data stale"
                s.header.stamp = rospy.Time.from_sec(t)
                bag.write("/middleway/state", s, rospy.Time.from_sec(t))


def test_shares_follow_the_schedule_and_gaps_are_not_counted(tmp_path):
    bag = tmp_path / "schedule.bag"
    # 10 s disengaged, 20 s VSL, 10 s Middleway, 5 s CBF, a 10 s recording gap, 5 s Normal.
    write_schedule_bag(bag, [(0, 10, 0, False), (10, 30, 2, True), (30, 40, 3, True), (40, 45, 4, True),
                             (55, 60, 1, True)])
    r = run_report(bag, tmp_path / "out")
    assert r.returncode == 0, r.stderr
    got = shares(tmp_path / "out")
    # Each cycle holds 0.1 s; the cycle before the gap is not counted (it holds across the gap).
    assert got["VSL"][0] == pytest.approx(20.0, abs=1e-6)
    assert got["Middleway"][0] == pytest.approx(10.0, abs=1e-6)
    assert got["CBF"][0] == pytest.approx(4.9, abs=1e-6)
    assert got["Normal"][0] == pytest.approx(5.0, abs=1e-6)
    engaged = 20.0 + 10.0 + 4.9 + 5.0
    assert got["VSL"][1] == pytest.approx(20.0 / engaged, abs=1e-4)
    assert got["Middleway"][1] == pytest.approx(10.0 / engaged, abs=1e-4)
    summary = (tmp_path / "out" / "summary.txt").read_text()
    assert "engaged 39.9 s" in summary
    assert "disengaged 10.0 s" in summary
    assert "10.1 s, not counted" in summary
    assert "VSL         50.1 %" in summary
    assert r.stdout == summary


def test_scene_bag_report(tmp_path):
    out = tmp_path / "scene"
    r = run_report(SCENE_BAG, out)
    assert r.returncode == 0, r.stderr
    got = shares(out)
    assert set(got) == {"Normal", "VSL", "Middleway", "CBF"}
    assert sum(s for _, s in got.values()) == pytest.approx(1.0, abs=1e-3)
    # The scripted scene: engaged at 5 s of 60 s; every engaged mode occurs.
    assert sum(sec for sec, _ in got.values()) == pytest.approx(55.0, abs=0.06)
    assert all(sec > 0.5 for sec, _ in got.values())
    w, h = png_size(out / "speed.png")
    assert (w, h) == (1210, 660)
    assert os.path.getsize(out / "speed.png") > 30000  # lines and shading, not an empty frame
    assert png_size(out / "vpr_minus_vsl.png") == (770, 462)
    assert png_size(out / "mode_shares.png") == (1210, 374)
    # The progress line ends at 100 %.
    assert r.stderr.strip().splitlines()[-1] == "reading /middleway/state: 100.0% (1201/1201 messages)"


def test_bag_without_the_controller_state_is_a_clear_error(tmp_path):
    bag = tmp_path / "no_state.bag"
    with rosbag.Bag(str(bag), "w") as b:
        b.write("/chatter", String(data="hi"), rospy.Time.from_sec(T0))
    r = run_report(bag, tmp_path / "out")
    assert r.returncode == 2
    assert "no /middleway/state (middleway_controller/MiddlewayState)" in r.stderr
    assert "/chatter (std_msgs/String)" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists()  # nothing half-written


def test_wrong_type_and_unreadable_bags_are_clear_errors(tmp_path):
    bag = tmp_path / "wrong_type.bag"
    with rosbag.Bag(str(bag), "w") as b:
        b.write("/middleway/state", String(data="x"), rospy.Time.from_sec(T0))
    r = run_report(bag, tmp_path / "out")
    assert r.returncode == 2 and "is std_msgs/String, expected middleway_controller/MiddlewayState" in r.stderr
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag at all" * 10)
    r = run_report(junk, tmp_path / "out")
    assert r.returncode == 2 and "cannot read the bag" in r.stderr and "Traceback" not in r.stderr
    r = run_report(tmp_path / "missing.bag", tmp_path / "out")
    assert r.returncode == 2 and "no such file" in r.stderr


def test_paper_rule_and_warnings_follow_the_schedule(tmp_path):
    """The paper's rule by hand: ego 2 m/s below the 55 mph limit is CBF-Mode, at the limit
    (and 0.3 m/s above: inside the 1 mph tolerance) VSL-Mode, 2 m/s above Middleway-Mode;
    Normal (no valid limit) has no paper mode. The controller's modes are set apart from the
    speeds on purpose: the two rules must not be the same count."""
    bag = tmp_path / "paper.bag"
    write_schedule_bag(bag, [
        (0, 10, 2, True, V_LIMIT_MPS - 2.0),                 # controller VSL, paper CBF-Mode
        (10, 20, 3, True, V_LIMIT_MPS, "hold"),              # controller Middleway, paper VSL-Mode
        (20, 26, 4, True, V_LIMIT_MPS + 0.3, "fcw"),         # controller CBF, paper VSL-Mode
        (26, 30, 4, True, V_LIMIT_MPS + 2.0),                # controller CBF, paper Middleway-Mode
        (30, 33, 1, True, 20.0),                             # Normal: no valid limit
        (33, 35, 2, True, V_LIMIT_MPS + 2.0, "fcw"),         # a second warning
    ])
    r = run_report(bag, tmp_path / "out")
    assert r.returncode == 0, r.stderr
    paper = shares_csv(tmp_path / "out" / "paper_rule_shares.csv", "paper_mode")
    assert paper["CBF-Mode"][0] == pytest.approx(10.0, abs=1e-6)
    assert paper["VSL-Mode"][0] == pytest.approx(16.0, abs=1e-6)
    assert paper["Middleway-Mode"][0] == pytest.approx(6.0, abs=1e-6)
    assert paper["no valid limit"][0] == pytest.approx(3.0, abs=1e-6)
    assert paper["VSL-Mode"][1] == pytest.approx(16.0 / 35.0, abs=1e-4)
    ctl = shares(tmp_path / "out")
    assert ctl["CBF"][0] == pytest.approx(10.0, abs=1e-6) and ctl["VSL"][0] == pytest.approx(12.0, abs=1e-6)
    with open(tmp_path / "out" / "warnings.csv") as f:
        rows = list(csv.DictReader(f))
    fcw = [w for w in rows if w["kind"] == "fcw"]
    hold = [w for w in rows if w["kind"] == "hold_back"]
    assert [(float(w["start_s"]) - T0, float(w["seconds"])) for w in fcw] == \
        [pytest.approx((20.0, 6.0), abs=1e-3), pytest.approx((33.0, 2.0), abs=1e-3)]
    assert len(hold) == 1 and float(hold[0]["seconds"]) == pytest.approx(10.0, abs=1e-6)
    summary = (tmp_path / "out" / "summary.txt").read_text()
    assert "forward-collision warnings: 2 (8.0 s)" in summary
    assert "at 20.0 s for 6.0 s: barrier demand below the car's authority" in summary
    assert "holding back (stale or missing lead data, not the barrier acting on a lead): 1 times, 10.0 s" in summary
    assert "tolerance 0.447 m/s = 1.0 mph" in summary


def latest_before(stamps, values, t):
    k = bisect.bisect_right(stamps, t) - 1
    return values[k] if k >= 0 else None


def test_stack_bag_shares_against_the_raw_inputs(tmp_path):
    """A bag the C++ stack recorded in closed loop. The paper's rule is counted here from the
    raw inputs (the ego speed on /car/state and the posted limit on /vsl/state, the latest of
    each at every controller cycle), the controller's rule from its laws applied to the
    cycle's values (CBF when engaged and u_safe < u_nom, then the selector: Normal without a
    valid limit, Middleway when v_pr - v_offset exceeds the limit, else VSL), never from the
    `mode` field the report reads."""
    out = tmp_path / "stack"
    r = run_report(STACK_BAG, out)
    assert r.returncode == 0, r.stderr
    with rosbag.Bag(STACK_BAG) as b:
        ego = [(m.header.stamp.to_sec(), m.speed_mps) for _, m, _ in b.read_messages(["/car/state"])]
        vsl = [(m.header.stamp.to_sec(), m.posted_limit_mph if m.valid else math.nan)
               for _, m, _ in b.read_messages(["/vsl/state"])]
        cycles = [m for _, m, _ in b.read_messages(["/middleway/state"])]
    ego.sort()
    vsl.sort()
    ego_t, ego_v = [t for t, _ in ego], [v for _, v in ego]
    vsl_t, vsl_mph = [t for t, _ in vsl], [v for _, v in vsl]
    tol = MiddlewayState.PAPER_RULE_TOLERANCE_MPS
    paper = {"CBF-Mode": 0.0, "VSL-Mode": 0.0, "Middleway-Mode": 0.0, "no valid limit": 0.0}
    ctl = {"Normal": 0.0, "VSL": 0.0, "Middleway": 0.0, "CBF": 0.0}
    engaged = 0.0
    for c, nxt in zip(cycles, cycles[1:]):
        t = c.header.stamp.to_sec()
        dt = nxt.header.stamp.to_sec() - t
        if not c.engaged or dt > 0.5:
            continue
        engaged += dt
        v = latest_before(ego_t, ego_v, t)
        limit_mph = latest_before(vsl_t, vsl_mph, t)
        if v is None or limit_mph is None or math.isnan(limit_mph):
            paper["no valid limit"] += dt
        else:
            limit = limit_mph * MPS_PER_MPH
            paper["CBF-Mode" if v < limit - tol else "Middleway-Mode" if v > limit + tol else "VSL-Mode"] += dt
        if c.u_safe_mps2 < c.u_nom_mps2:
            ctl["CBF"] += dt
        elif not c.vsl_valid:
            ctl["Normal"] += dt
        elif c.v_pr_valid and c.v_pr_mps - c.v_offset_mps > c.v_vsl_mps:
            ctl["Middleway"] += dt
        else:
            ctl["VSL"] += dt
    got_paper = shares_csv(out / "paper_rule_shares.csv", "paper_mode")
    got_ctl = shares(out)
    # Every controller mode and every paper mode occurs in this drive.
    assert all(x > 0.4 for x in paper.values()) and all(x > 2.0 for x in ctl.values())
    # The inputs are sampled at their own rates (/car/state 50 Hz, /vsl/state 10 Hz) rather
    # than the values the cycle carried: agreement within 1 % of the engaged time.
    for name, sec in paper.items():
        assert got_paper[name][0] == pytest.approx(sec, abs=0.01 * engaged), name
    for name, sec in ctl.items():
        assert got_ctl[name][0] == pytest.approx(sec, abs=0.01 * engaged), name
    summary = (out / "summary.txt").read_text()
    # Forward-collision warnings: each rise of the raw fcw flag is one warning (the bag holds
    # the fields since it was re-recorded with the current MiddlewayState).
    rises = sum(1 for a, b in zip(cycles, cycles[1:]) if b.fcw and not a.fcw) + int(cycles[0].fcw)
    assert f"forward-collision warnings: {rises} (" in summary, summary
