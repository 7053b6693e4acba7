"""pytest of `rosrun vsl_viz report`: mode shares that follow from the bag, plots, progress,
and clear errors (non-zero exit) for bags it cannot use. Runs with /usr/bin/python3 (rosbag)."""
import csv
import math
import os
import subprocess
import sys

import pytest
import rosbag
import rospy
from middleway_controller.msg import MiddlewayState
from std_msgs.msg import String

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT = os.path.join(HERE, "..", "scripts", "report")
SCENE_BAG = os.environ.get("MW_VIZ_BAG", os.path.join(HERE, "..", "..", "..", "bags", "viz_scene.bag"))
T0 = 1700000000.0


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


def write_schedule_bag(path, schedule, rate_hz=10.0):
    """schedule: (start_s, end_s, mode, engaged); one MiddlewayState per 1/rate_hz in each."""
    with rosbag.Bag(str(path), "w") as bag:
        for start, end, mode, engaged in schedule:
            n = int(round((end - start) * rate_hz))
            for i in range(n):
                t = T0 + start + i / rate_hz
                s = MiddlewayState(mode=mode, engaged=engaged, v_ego_mps=25.0, v_pr_mps=28.0, v_pr_valid=True,
                                   v_vsl_mps=24.587, vsl_valid=mode in (2, 3, 4), v_des_mps=25.0,
                                   v_offset_mps=4.0)
                s.mode_name = ["Disengaged", "Normal", "VSL", "Middleway", "CBF"][mode]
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
    # Independent count from the bag: 20 Hz cycles in Middleway x 0.05 s.
    with rosbag.Bag(str(SCENE_BAG)) as b:
        n_mw = sum(1 for _, m, _ in b.read_messages(["/middleway/state"]) if m.engaged and m.mode == 3)
    assert got["Middleway"][0] == pytest.approx(n_mw * 0.05, abs=0.06)
    w, h = png_size(out / "speed.png")
    assert (w, h) == (1210, 528)
    assert os.path.getsize(out / "speed.png") > 30000  # lines and shading, not an empty frame
    assert png_size(out / "vpr_minus_vsl.png") == (770, 462)
    assert png_size(out / "mode_shares.png") == (770, 352)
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
