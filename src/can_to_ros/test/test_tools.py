"""can_decode and can_to_bag on the sample drive and on bad input (pytest, /usr/bin/python3)."""
import json
import os
import subprocess

import rosbag

DECODE = os.environ["CAN_DECODE"]
TO_BAG = os.environ["CAN_TO_BAG"]
PKG = os.environ["CAN_TO_ROS_DIR"]
CANDUMP = os.path.join(PKG, "data", "sample_drive.candump")
CSV = os.path.join(PKG, "data", "sample_drive.csv")


def run(args, stdin=None):
    return subprocess.run(args, input=stdin, capture_output=True, text=True, timeout=120)


def test_can_decode_sample_json_lines():
    r = run([DECODE, CANDUMP])
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    n_frames = sum(1 for _ in open(CANDUMP))
    assert len(lines) == n_frames
    objs = [json.loads(l) for l in lines[:2000]]
    for o in objs:
        assert set(["t", "bus", "id", "name", "signals", "checksum_ok"]) <= set(o)
    speed = next(o for o in objs if o["name"] == "SPEED" and o["t"] > 1700000001.5)
    assert speed["checksum_ok"] is True
    assert abs(speed["signals"]["SPEED"] / 3.6 - 2.5 * (speed["t"] - 1700000000.0)) < 0.01
    track = next(o for o in objs if o["name"] == "TRACK_A_1" and o["bus"] == 1)
    assert set(track["signals"]) == {"COUNTER", "LAT_DIST", "LONG_DIST", "NEW_TRACK", "REL_SPEED", "VALID", "CHECKSUM"}
    assert "1 bad length, 2 bad checksum, 60 unknown id), 0 bad lines" in r.stderr


def test_can_decode_csv_matches_candump():
    a = run([DECODE, CANDUMP]).stdout.splitlines()
    b = run([DECODE, "--format", "csv", CSV]).stdout.splitlines()
    assert len(a) == len(b)
    for x, y in zip(a[::997], b[::997]):
        assert json.loads(x) == json.loads(y)


def test_can_decode_bad_input_from_stdin():
    log = ("(1700000000.000000) can0 0B4#00000000000001BD\n"
           "\n"
           "(1700000000.010000) can0 B4#000000000001BD\n"
           "(5.90E+90) can0 0B4#00000000000001BD\n"
           "garbage\n"
           "(1700000000.020000) can0 0B4#00000000000001BE\n"
           "(1700000000.030000) can0 0B4#00000000000001\n")
    r = run([DECODE, "-"], stdin=log)
    assert r.returncode == 0
    objs = [json.loads(l) for l in r.stdout.splitlines()]
    assert [o.get("error") for o in objs] == [None, "bad_checksum", "bad_length"]
    assert objs[1]["signals"] == {} and objs[1]["checksum_ok"] is False
    assert "4 bad lines (first: line 2, empty line)" in r.stderr


def test_can_decode_unusable_input_and_usage():
    r = run([DECODE, "--format", "csv", "-"], stdin="a,b\n5.90E+90\n")
    assert r.returncode == 1 and "no frame" in r.stderr
    assert run([DECODE, "/nonexistent.candump"]).returncode == 2
    assert run([DECODE]).returncode == 2
    r = run([DECODE, "--dbc", "other.dbc", CANDUMP])
    assert r.returncode == 2 and "not compiled in" in r.stderr


def test_can_decode_selects_a_compiled_in_dbc():
    log = "(1.0) can1 180#074000FCE0F9C1D2\n"  # TRACK_A_0, REL_SPEED raw -100
    # fix the checksum for 0x180
    data = bytes.fromhex("074000FCE0F9C100")
    cs = (8 + 0x80 + 0x01 + sum(data[:-1])) & 0xFF
    log = f"(1.0) can1 180#{data[:-1].hex().upper()}{cs:02X}\n"
    a = json.loads(run([DECODE, "-"], stdin=log).stdout)
    b = json.loads(run([DECODE, "--dbc", "rav4_tss2_strym_scales.dbc", "-"], stdin=log).stdout)
    assert a["signals"]["REL_SPEED"] == -2.5
    assert abs(b["signals"]["REL_SPEED"] - (-1.785)) < 1e-9


def test_can_to_bag_sample(tmp_path):
    out = str(tmp_path / "sample.bag")
    r = run([TO_BAG, CANDUMP, out])
    assert r.returncode == 0, r.stderr
    assert "2 bad checksum" in r.stderr and "wrote" in r.stderr
    bag = rosbag.Bag(out)
    info = bag.get_type_and_topic_info().topics
    assert info["/car/state"].msg_type == "can_to_ros/VehicleState"
    assert info["/car/radar/tracks"].message_count == 1200
    assert info["/car/can/rx"].message_count == sum(1 for _ in open(CANDUMP))
    speeds = [(t.to_sec(), m.speed_mps) for _, m, t in bag.read_messages(topics=["/car/state"])]
    assert abs(max(v for _, v in speeds) - 26.5) < 0.05
    assert all(abs(m.header.stamp.to_sec() - t.to_sec()) < 1e-6
               for _, m, t in bag.read_messages(topics=["/car/cruise"]))
    engaged = [m.controls_allowed for _, m, t in bag.read_messages(topics=["/car/cruise"])
               if 1700000020.0 < t.to_sec() < 1700000021.0]
    assert engaged and all(engaged)
    bag.close()


def test_can_to_bag_errors(tmp_path):
    assert run([TO_BAG, CANDUMP]).returncode == 2
    r = run([TO_BAG, "-", str(tmp_path / "x.bag")], stdin="\n\nnot a log\n")
    assert r.returncode == 1 and "3 bad lines" in r.stderr
