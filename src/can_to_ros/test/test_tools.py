"""can_decode and can_to_bag on the sample drive and on bad input (pytest, /usr/bin/python3)."""
import json
import os
import shutil
import signal
import subprocess
import time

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
    assert "1 bad length, 2 bad checksum, 60 unknown id, 0 error frames), 0 bad lines" in r.stderr
    assert all(o["extended"] is False for o in objs)  # the sample has only standard ids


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
    assert r.returncode == 2 and "no frame" in r.stderr and len(r.stderr.splitlines()) == 1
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


def test_can_to_bag_lz4(tmp_path):
    out = str(tmp_path / "lz4.bag")
    r = run([TO_BAG, "--lz4", CANDUMP, out])
    assert r.returncode == 0, r.stderr
    bag = rosbag.Bag(out)
    assert bag.get_compression_info().compression == "lz4"
    assert bag.get_message_count(topic_filters=["/car/can/rx"]) == sum(1 for _ in open(CANDUMP))
    assert bag.get_message_count(topic_filters=["/car/radar/tracks"]) == 1200
    bag.close()


def test_can_to_bag_errors(tmp_path):
    assert run([TO_BAG, CANDUMP]).returncode == 2
    r = run([TO_BAG, "-", str(tmp_path / "x.bag")], stdin="\n\nnot a log\n")
    assert r.returncode == 2 and "3 lines, 3 bad (first: line 1, empty line)" in r.stderr
    assert len(r.stderr.splitlines()) == 1
    assert os.listdir(tmp_path) == []  # no bag, empty or not, and no temporary file


# ---- issue 11: inputs that were misread ------------------------------------------------------

def speed_line(t="1700000000.000000", bus="can0", fid="0B4", data="00000000000001BD"):
    return f"({t}) {bus} {fid}#{data}\n"


def decode(log, *args):
    r = run([DECODE, *args, "-"], stdin=log)
    return r, [json.loads(l) for l in r.stdout.splitlines()]


def test_can_decode_time_is_a_plain_decimal():
    # strtod read (0x10) as t=16.0; an exponent rounded past a millisecond is a spreadsheet's
    r, objs = decode(speed_line(t="0x10") + speed_line(t="1.58077E+09") + speed_line(t="1.5807700001E+09")
                     + speed_line(t="1.580770000123456E+09") + speed_line(t="inf") + speed_line(t="+5")
                     + speed_line())
    assert r.returncode == 0, r.stderr
    assert [o["t"] for o in objs] == [1580770000.123456, 1700000000.0]
    assert ", 5 bad lines (first: line 1, bad timestamp)" in r.stderr
    r, _ = decode(speed_line(t="1.58077E+09") + speed_line())
    assert "(first: line 1, timestamp in exponent notation rounded to more than a millisecond" in r.stderr


def test_can_decode_lengths_the_bus_allows():
    fd11 = "0B4##0" + "00" * 11
    fd12 = "0B4##0" + "00" * 12
    classic9 = "0B4#" + "00" * 9
    log = "".join(f"(1.{i}) can0 {f}\n" for i, f in enumerate([fd11, fd12, classic9]))
    r, objs = decode(log)
    assert r.returncode == 0, r.stderr
    assert len(objs) == 1 and objs[0]["t"] == 1.1  # only the 12-byte CAN FD frame
    assert objs[0]["error"] == "bad_length"  # SPEED is 8 bytes
    assert ", 2 bad lines (first: line 1, CAN FD data of a length no DLC codes" in r.stderr
    r = run([DECODE, "--format", "csv", "-"], stdin="1.0,0,180," + "00" * 11 + ",11\n1.1,0,180," + "00" * 8 + ",8\n")
    assert r.returncode == 0 and "1 bad lines (first: line 1, MessageLength is no CAN" in r.stderr


def test_can_decode_extended_and_flag_bits():
    log = (speed_line(fid="0B4") + speed_line(fid="000000B4") + speed_line(fid="800000B4")
           + speed_line(fid="400000B4") + "(2.0) can0 20000004#0004000000000000\n")
    r, objs = decode(log)
    assert r.returncode == 0, r.stderr
    std, ext, err = objs
    assert (std["id"], std["extended"], std["name"]) == (180, False, "SPEED")
    assert (ext["id"], ext["extended"], ext["name"], ext["error"]) == (180, True, None, "unknown_id")
    assert err["error"] == "error_frame" and err["name"] is None
    # one unknown id (the extended 0xB4), the error frame counted as such; EFF/RTR flag bits are bad lines
    assert "(1 decoded, 0 bad length, 0 bad checksum, 1 unknown id, 1 error frames), 2 bad lines (first: line 3" in r.stderr


def test_can_decode_directory_and_unreadable(tmp_path):
    r = run([DECODE, str(tmp_path)])
    assert r.returncode == 2 and "is a directory" in r.stderr and len(r.stderr.splitlines()) == 1
    r = run([DECODE, "--dbc", str(tmp_path), CANDUMP])
    assert r.returncode == 2


def test_can_decode_dbc_file_must_be_the_compiled_in_one(tmp_path):
    fake = tmp_path / "rav4_tss2.dbc"
    fake.write_text("garbage, not a DBC\n")
    r = run([DECODE, "--dbc", str(fake), CANDUMP])
    assert r.returncode == 2 and "contents differ" in r.stderr and r.stdout == ""
    real = tmp_path / "real" / "rav4_tss2.dbc"
    real.parent.mkdir()
    shutil.copy(os.path.join(PKG, "dbc", "rav4_tss2.dbc"), real)
    r = run([DECODE, "--dbc", str(real), "-"], stdin=speed_line())
    assert r.returncode == 0 and "compiled-in rav4_tss2.dbc" in r.stderr
    real.write_text(real.read_text() + "\n")  # one byte more: another DBC
    assert run([DECODE, "--dbc", str(real), "-"], stdin=speed_line()).returncode == 2


def coarse_csv(n_frames=931, n_stamps=64, fmt=lambda t: "%d" % t):
    rows = ["Time,Bus,MessageID,Message,MessageLength"]
    for i in range(n_frames):
        t = 1580770000 + (i * n_stamps) // n_frames
        rows.append(f"{fmt(t)},0,180,00000000000001BD,8")
    return "\n".join(rows) + "\n"


def test_coarse_and_rounded_csv_times(tmp_path):
    r = run([DECODE, "--format", "csv", "-"], stdin=coarse_csv())
    assert r.returncode == 0, r.stderr
    warn = [l for l in r.stderr.splitlines() if "warning" in l]
    assert len(warn) == 1 and "coarser than the bus allows" in warn[0] and "931 frames on 64 distinct" in warn[0]
    # the bundled log has microsecond stamps: no warning
    assert "warning" not in run([DECODE, CSV]).stderr
    # Excel's 1.58077E+09 loses 10,000 s: every row is a bad line, so no frame at all: exit 2
    r = run([DECODE, "--format", "csv", "-"], stdin=coarse_csv(fmt=lambda t: "1.58077E+09"))
    assert r.returncode == 2 and "exponent notation" in r.stderr and len(r.stderr.splitlines()) == 1
    out = tmp_path / "x.bag"
    r = run([TO_BAG, "--format", "csv", "-", str(out)], stdin=coarse_csv())
    assert r.returncode == 0 and "coarser than the bus allows" in r.stderr


# ---- issue 11: can_to_bag never loses a user's data --------------------------------------------

def test_can_to_bag_refuses_its_own_input(tmp_path):
    log = tmp_path / "drive.candump"
    shutil.copy(CANDUMP, log)
    before = log.read_bytes()
    for out in (log, tmp_path / "link.bag"):
        if out != log:
            os.link(log, out)  # another name, the same inode
        r = run([TO_BAG, "--force", str(log), str(out)])
        assert r.returncode == 2 and "is the log itself" in r.stderr, r.stderr
        assert log.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["drive.candump", "link.bag"]


def test_can_to_bag_overwrites_only_with_force(tmp_path):
    out = tmp_path / "old.bag"
    out.write_bytes(b"the user's old bag")
    r = run([TO_BAG, CANDUMP, str(out)])
    assert r.returncode == 2 and "--force" in r.stderr and len(r.stderr.splitlines()) == 1
    assert out.read_bytes() == b"the user's old bag"
    # --force with a log without frames: the old bag stays, nothing else is left behind
    r = run([TO_BAG, "--force", "-", str(out)], stdin="garbage\n")
    assert r.returncode == 2 and out.read_bytes() == b"the user's old bag"
    assert os.listdir(tmp_path) == ["old.bag"]
    r = run([TO_BAG, "--force", "-", str(out)], stdin=speed_line() * 3)
    assert r.returncode == 0, r.stderr
    bag = rosbag.Bag(str(out))
    assert bag.get_message_count(topic_filters=["/car/can/rx"]) == 3
    bag.close()
    assert os.listdir(tmp_path) == ["old.bag"]
    assert run([TO_BAG, CANDUMP, str(tmp_path)]).returncode == 2  # a directory, --force or not
    assert run([TO_BAG, "--force", CANDUMP, str(tmp_path)]).returncode == 2


def test_can_to_bag_stamps_a_bag_cannot_hold_are_bad_lines(tmp_path):
    good = [speed_line(t="1700000000.%06d" % i) for i in range(5)]
    log = good[0] + speed_line(t="0") + good[1] + speed_line(t="0.0000000001") + good[2] \
        + speed_line(t="4294967296.5") + good[3] + speed_line(t="99999999999") + good[4]
    out = tmp_path / "x.bag"
    r = run([TO_BAG, "-", str(out)], stdin=log)
    assert r.returncode == 0, r.stderr
    assert "9 lines, 5 frames" in r.stderr
    assert "4 bad lines (first: line 2, stamp outside what a bag can hold" in r.stderr
    bag = rosbag.Bag(str(out))
    stamps = [t.to_sec() for _, _, t in bag.read_messages(topics=["/car/can/rx"])]
    bag.close()
    assert len(stamps) == 5 and all(abs(t - 1700000000.0) < 1e-3 for t in stamps)


def test_can_to_bag_interrupted_leaves_nothing(tmp_path):
    out = tmp_path / "x.bag"
    p = subprocess.Popen([TO_BAG, "-", str(out)], stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdin.write(speed_line().encode() * 2000)
    p.stdin.flush()
    deadline = time.time() + 10
    while not [n for n in os.listdir(tmp_path) if n.startswith(".x.bag.")] and time.time() < deadline:
        time.sleep(0.02)
    assert [n for n in os.listdir(tmp_path) if n.startswith(".x.bag.")], "no temporary bag appeared"
    p.send_signal(signal.SIGTERM)
    p.wait(timeout=10)
    assert p.returncode == -signal.SIGTERM
    assert os.listdir(tmp_path) == []


# ---- issue 14: the numbers are the shortest decimals, laid out as before -----------------------

def nlohmann_layout(x):
    """Independent oracle: Python's repr (David Gay's shortest digits) laid out as nlohmann-json
    prints doubles (fixed up to 15 integer digits with '.0' for whole numbers, else d.ddde+XX)."""
    import decimal
    import math
    if x == 0:
        return "-0.0" if math.copysign(1, x) < 0 else "0.0"
    sign = "-" if x < 0 else ""
    t = decimal.Decimal(repr(abs(x))).normalize().as_tuple()
    digits = "".join(map(str, t.digits))
    k, n = len(digits), len(digits) + t.exponent
    if k <= n <= 15:
        return sign + digits + "0" * (n - k) + ".0"
    if 0 < n <= 15:
        return sign + digits[:n] + "." + digits[n:]
    if -4 < n <= 0:
        return sign + "0." + "0" * -n + digits
    e = n - 1
    return sign + digits[0] + ("." + digits[1:] if k > 1 else "") + "e" + ("-" if e < 0 else "+") + "%02d" % abs(e)


def test_can_decode_numbers_are_shortest_decimals():
    import random
    rng = random.Random(14)
    ids = [0x0B4, 0x0AA, 0x180, 0x181, 0x1A0, 0x1D2, 0x2C1, 0x343]
    lines = []
    for i in range(2500):
        fid = rng.choice(ids)
        data = bytearray(rng.randrange(256) for _ in range(8))
        data[7] = (8 + (fid & 0xFF) + (fid >> 8) + sum(data[:7])) & 0xFF  # Toyota rule, dbc/README.md
        decimals = rng.randrange(0, 10)
        # from 2^32 s on, a microsecond is less than two ulps: the digits are no longer the integer's
        t = rng.uniform(*rng.choice([(0, 10), (0, 4.2e9), (4.3e9, 9e9), (9e9, 1e11)]))
        lines.append(f"({t:.{decimals}f}) can{rng.randrange(2)} {fid:03X}#{data.hex().upper()}")
    r = run([DECODE, "-"], stdin="\n".join(lines) + "\n")
    assert r.returncode == 0, r.stderr
    n_numbers = 0
    for line in r.stdout.splitlines():
        o = json.loads(line, parse_float=str)  # the number's text as printed
        for text in [o["t"]] + [v for v in o["signals"].values() if isinstance(v, str)]:
            assert text == nlohmann_layout(float(text)), (text, line)
            n_numbers += 1
    assert n_numbers > 5000
