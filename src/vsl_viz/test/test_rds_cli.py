"""The rds_latency command end to end: outputs, exit codes and messages on bad input, and
trajectories from drive bags (/gps/fix and /vsl/state), on a small hand-made RDS file whose
errors are known by hand."""

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(PKG, "src"))
from vsl_viz import rds  # noqa: E402

SCRIPT = os.path.join(PKG, "scripts", "rds_latency")
MM_LINE = os.path.join(PKG, "..", "gps2vsl", "data", "mm_locations.csv")  # the corridor line
REPO = os.path.normpath(os.path.join(PKG, "..", ".."))
T0 = 1720436430.0
N_BINS = 40
STATIONS = (60.0, 60.5, 61.0, 61.5, 62.0)
# Constant in space, falling 1 mph per bin: estimate - ideal is +0.5 mph in real time and
# +0.5 + 2 per minute of latency, with no spread.
KNOWN_MEAN = {"0": 0.5, "60": 2.5, "120": 4.5, "300": 10.5}


def speed_at_bin(b):
    return 70.0 - 1.0 * b


@pytest.fixture
def rds_csv(tmp_path):
    p = tmp_path / "morning.csv"
    with open(p, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["tdot_milemarker", "time_unix_fix"] +
                   ["lane%d_%s" % (k, q) for k in range(1, 5) for q in ("speed", "volume", "occ")]
                   + ["milemarker"])
        for mm in STATIONS:
            for b in range(N_BINS):
                v = speed_at_bin(b)
                w.writerow([mm, T0 + 30 * b] + [v, 10, 10] * 4 + [mm])
    return str(p)


def run(*args):
    env = dict(os.environ, PATH="/usr/sbin:/usr/bin:/sbin:/bin:" + os.environ.get("PATH", ""))
    return subprocess.run(["/usr/bin/python3", SCRIPT] + list(args), capture_output=True,
                          text=True, env=env, timeout=300)


def test_probes_end_to_end(rds_csv, tmp_path):
    out = tmp_path / "out"
    r = run(rds_csv, "--out", str(out))
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["lane"] == 1 and s["latencies_s"] == [0.0, 60.0, 120.0, 300.0]
    assert s["trajectory"]["kind"] == "virtual westbound probes"
    assert s["trajectory"]["probes"] == 10  # one every 2 min over 20 min, room for one bin
    for L, mean in KNOWN_MEAN.items():
        e = s["errors"][L]
        assert e["mean_mph"] == pytest.approx(mean)
        assert e["std_mph"] == pytest.approx(0.0, abs=1e-9)
    assert s["data_quality"]["unusable_cells"] == 0
    per = s["per_trajectory_std"]["300"]
    assert per["trajectories"] >= 5 and per["median_std_mph"] == pytest.approx(0.0, abs=1e-9)
    for png in ("trajectory.png", "error_distributions.png", "speed_field.png"):
        data = (out / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000
    with open(out / "estimates.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == s["points"]
    scored = [r for r in rows if r["scored"] == "1"]
    assert len(scored) == s["points_scored"]
    r0 = scored[0]
    assert float(r0["latency_0s_mph"]) - float(r0["ideal_mph"]) == pytest.approx(0.5, abs=1e-3)
    assert "real time" in r.stdout and "2.35" in r.stdout  # the table, with the paper's figure


def test_other_latencies_and_lane(rds_csv, tmp_path):
    r = run(rds_csv, "--lane", "3", "--latency", "30,0", "--no-plots", "--out",
            str(tmp_path / "o"))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["lane"] == 3 and s["latencies_s"] == [0.0, 30.0]
    assert s["errors"]["30"]["mean_mph"] == pytest.approx(1.5)
    assert not (tmp_path / "o" / "trajectory.png").exists()


@pytest.mark.parametrize("args,message", [
    (["/nonexistent.csv"], "cannot read RDS file"),
    (["{csv}", "--lane", "7"], "--lane must be one of"),
    (["{csv}", "--latency", "soon"], "--latency takes seconds"),
    (["{csv}", "--from-mm", "50"], "westbound probes need"),
    (["{csv}", "--bag", "/nonexistent.bag"], "does not exist"),
])
def test_bad_input_exits_2_with_a_reason(rds_csv, tmp_path, args, message):
    args = [a.replace("{csv}", rds_csv) for a in args]
    r = run(*(args + ["--out", str(tmp_path / "o")]))
    assert r.returncode == 2
    assert message in r.stderr
    assert "Traceback" not in r.stderr


def test_missing_out_is_a_usage_error(rds_csv):
    r = run(rds_csv)
    assert r.returncode == 2 and "--out" in r.stderr


# -- drive bags ---------------------------------------------------------------------------

def probe_track(rds_csv):
    field = rds.load_rds(rds_csv, 1)
    t, x, _, finished = rds.drive_probe(field, T0 + 400.0, 62.0, 60.0)
    assert finished
    return t, x


def mm_to_latlon(x):
    mm, lat, lon = np.loadtxt(MM_LINE, delimiter=",", skiprows=1, unpack=True)
    order = np.argsort(mm)
    return np.interp(x, mm[order], lat[order]), np.interp(x, mm[order], lon[order])


def write_gps_bag(path, t, x, time_offset=0.0):
    import rosbag
    import rospy
    from sensor_msgs.msg import NavSatFix, NavSatStatus
    tf = np.arange(t[0], t[-1], 0.2)  # a 5 Hz GPS
    xf = np.interp(tf, t, x)
    # then 60 s back eastbound, which the tool must drop
    te = tf[-1] + np.arange(1, 300) * 0.2
    xe = xf[-1] + (te - tf[-1]) * 60.0 / 3600.0
    tt, xx = np.concatenate([tf, te]), np.concatenate([xf, xe])
    lat, lon = mm_to_latlon(xx)
    with rosbag.Bag(path, "w") as bag:
        for k in range(tt.size):
            m = NavSatFix()
            m.header.stamp = rospy.Time.from_sec(tt[k] - time_offset)
            m.header.frame_id = "gps"
            m.latitude, m.longitude, m.altitude = lat[k], lon[k], 180.0
            m.status.status = NavSatStatus.STATUS_NO_FIX if k % 50 == 7 else \
                NavSatStatus.STATUS_FIX
            bag.write("/gps/fix", m, m.header.stamp)
    return int(sum(1 for k in range(tt.size) if k % 50 == 7))


def vsl_state_class():
    """gps2vsl/VslState from its .msg file (the message package need not be built)."""
    import genpy.dynamic
    from std_msgs.msg import Header
    with open(os.path.join(REPO, "src", "gps2vsl", "msg", "VslState.msg")) as fh:
        text = fh.read()
    full = text + "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n" + Header._full_text
    return genpy.dynamic.generate_dynamic("gps2vsl/VslState", full)["gps2vsl/VslState"]


def test_bag_with_gps_fix(rds_csv, tmp_path):
    t, x = probe_track(rds_csv)
    bag = str(tmp_path / "drive.bag")
    n_no_fix = write_gps_bag(bag, t, x)
    out = tmp_path / "o"
    r = run(rds_csv, "--bag", bag, "--latency", "0,60,120,300,600", "--out", str(out))
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    # the drive starts 400 s into the file: nothing was reported 600 s before it
    assert s["errors"]["600"]["n"] == 0 and s["errors"]["600"]["std_mph"] is None
    tr = s["trajectory"]
    assert tr["topic"] == "/gps/fix" and tr["type"] == "sensor_msgs/NavSatFix"
    assert tr["dropped"]["no_fix"] == n_no_fix
    assert tr["dropped"]["eastbound"] >= 55  # the 60 s back east, at 1 Hz
    assert tr["dropped"]["off_the_i24_line"] == 0
    for L, mean in KNOWN_MEAN.items():
        assert s["errors"][L]["mean_mph"] == pytest.approx(mean, abs=1e-6)
    # the bag's westbound leg, at 1 Hz, is the probe's trajectory
    assert abs(s["points"] - t.size) <= 2
    assert (out / "trajectory.png").exists()


def test_bag_on_sim_time_needs_an_offset(rds_csv, tmp_path):
    t, x = probe_track(rds_csv)
    bag = str(tmp_path / "sim.bag")
    offset = T0 - 100.0  # the drive's stamps start near 500 s, as on sim time
    write_gps_bag(bag, t, x, time_offset=offset)
    r = run(rds_csv, "--bag", bag, "--out", str(tmp_path / "o"))
    assert r.returncode == 2
    assert "does not overlap the RDS file" in r.stderr and "--bag-time-offset" in r.stderr
    r = run(rds_csv, "--bag", bag, "--bag-time-offset", "%.0f" % offset, "--no-plots",
            "--out", str(tmp_path / "o"))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["errors"]["60"]["mean_mph"] == pytest.approx(2.5, abs=1e-6)


def test_bag_with_vsl_state(rds_csv, tmp_path):
    import rosbag
    import rospy
    VslState = vsl_state_class()
    t, x = probe_track(rds_csv)
    bag = str(tmp_path / "vsl.bag")
    with rosbag.Bag(bag, "w") as b:
        for k in range(t.size):
            m = VslState()
            m.header.stamp = rospy.Time.from_sec(t[k])
            m.in_corridor = True
            m.direction = 2  # west
            m.vehicle_mile_marker = x[k]
            m.gantry_mile_marker = m.distance_to_gantry_m = float("nan")
            m.posted_limit_mps = m.posted_limit_mph = m.age_s = float("nan")
            if k % 40 == 5:
                m.direction = 1  # east: dropped
            if k % 40 == 6:
                m.vehicle_mile_marker = float("nan")
            if k % 40 == 7:
                m.in_corridor = False
            b.write("/vsl/state", m, m.header.stamp)
    r = run(rds_csv, "--bag", bag, "--no-plots", "--out", str(tmp_path / "o"))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    tr = s["trajectory"]
    n_each = sum(1 for k in range(t.size) if k % 40 == 5)
    assert tr["topic"] == "/vsl/state"
    assert tr["dropped"] == {"eastbound": n_each, "no_mile_marker": n_each,
                             "outside_corridor": n_each}
    assert tr["points_1hz"] == t.size - 3 * n_each
    assert s["errors"]["0"]["mean_mph"] == pytest.approx(0.5, abs=1e-6)


def test_bag_without_the_topics_names_what_it_has(rds_csv, tmp_path):
    import rosbag
    from std_msgs.msg import Float64
    bag = str(tmp_path / "other.bag")
    import rospy
    with rosbag.Bag(bag, "w") as b:
        b.write("/car/state/vel_x", Float64(20.0), rospy.Time.from_sec(T0))
    r = run(rds_csv, "--bag", bag, "--out", str(tmp_path / "o"))
    assert r.returncode == 2
    assert "neither /vsl/state" in r.stderr and "/car/state/vel_x (std_msgs/Float64)" in r.stderr
