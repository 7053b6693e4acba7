"""Property tests of can_decode and can_to_bag: generated bad inputs (garbage, binary, truncations,
extreme numbers, wrong types, bad arguments) never give a traceback, a crash or a partial or
destroyed output file. An input without a single frame, and every bad argument, is exit 2 with
exactly one line on stderr; an input with frames is exit 0 and its counts add up.

Inputs come from a seeded generator (the same cases every run; MW_PROPERTY_SEED picks another).
Run by can_to_ros_tools_test with test_tools.py (pytest, /usr/bin/python3).
"""
import json
import os
import random
import re
import subprocess

import pytest

DECODE = os.environ["CAN_DECODE"]
TO_BAG = os.environ["CAN_TO_BAG"]
PKG = os.environ["CAN_TO_ROS_DIR"]
SEED = int(os.environ.get("MW_PROPERTY_SEED", "20261215"))
CASES = int(os.environ.get("MW_PROPERTY_CASES", "60"))

GOOD_CANDUMP = ["(1700000000.001000) can0 0B4#00000000000001BD",
                "(1700000000.010000) can1 180#074000FCE0F9C1A9",
                "(1700000000.020000) can0 18DAF110#0201",
                "(1700000000.030000) can0 343#R"]
GOOD_CSV = ["Time,Bus,MessageID,Message,MessageLength",
            "1700000000.001,0,180,00000000000001BD,8",
            "1700000000.010,1,0x180,0x074000FCE0F9C1A9,8"]
EXTREME = ["1e308", "-1", "1e-400", "99999999999999999999999999", "nan", "inf", "-inf", "0x10", "1e+99999",
           "4294967296", "18446744073709551616", "-0", "0.", ".", "", " ", "1,5", "1..5", "1e", "e5",
           "FFFFFFFF", "7FF", "800", "1FFFFFFF", "20000000", "00", "0" * 70, "9" * 30]
WORDS = ["can0", "vcan99999", "can", "#", "##", "#R", "##Z", "(", ")", "()", "R", "T", ",", "0x", "Time",
         "Bus", "MessageID", "Message", "MessageLength", "\t", "\r", "\x00", "\xff", "é", "\\", '"']


def run(args, stdin=None):
    return subprocess.run(args, input=stdin, capture_output=True, timeout=60)


def garbage_text(rng):
    return "".join(rng.choice(WORDS + EXTREME + [chr(rng.randrange(32, 127))]) for _ in range(rng.randrange(1, 40)))


def frameless_inputs(rng, csv):
    """Inputs that hold no valid frame: each one must be refused as a whole."""
    yield b""
    yield b"\n\n\n"
    yield bytes(rng.randrange(256) for _ in range(rng.randrange(1, 3000))).replace(b"(", b"").replace(b",", b"")
    yield b"\x00" * 70000 + b"\n"  # a line longer than the reader takes
    for _ in range(CASES):
        kind = rng.randrange(4)
        if kind == 0:  # garbage words without the structure of a line
            text = "\n".join(garbage_text(rng).replace("#", "").replace(",", ";") for _ in range(rng.randrange(1, 5)))
        elif kind == 1 and not csv:  # a candump line with one field replaced by an extreme or wrong value
            t, iface, frame = "1700000000.001000", "can0", "0B4#00000000000001BD"
            field = rng.randrange(3)
            bad = rng.choice(["1e308", "-1", "nan", "inf", "0x10", "1e+99999", "99999999999999999999", "abc", "",
                              "1.58077E+09", "(1)"])
            if field == 0:
                t = bad
            elif field == 1:
                iface = rng.choice(["can99999", "can256", "", "x y"])
            else:
                frame = rng.choice(["FFF#00", "800000B4#00", "400000B4#00", "B4#00", "0B4#0", "0B4#" + "00" * 9,
                                    "0B4##0" + "00" * 11, "0B4##Z00", "0B4", "0B4#00 junk", "0G4#00", "#00"])
            text = f"({t}) {iface} {frame}"
        elif kind == 1:  # a CSV row with one field replaced
            fields = ["1700000000.001", "0", "180", "00000000000001BD", "8"]
            common = ["1e308", "-1", "nan", "0x10", "abc", "", "5.90E+90", "1.58077E+09", "1,2"]
            bad_by_field = [common + ["inf", "+5"], common + ["300", "1.0", "0x1"],
                            common + ["0x20000000", "536870912", "-180", "1e3"],
                            ["zz", "5.90E+90", "1c4800", "0x", "00000000001c48", "00000000000001BD00"],
                            common + ["11", "99", "9", "0x8"]]
            i = rng.randrange(5)
            fields[i] = rng.choice(bad_by_field[i])
            text = ",".join(fields)
        elif kind == 2:  # a truncation of a good line that leaves no complete frame
            line = rng.choice(GOOD_CSV[1:] if csv else GOOD_CANDUMP[:2])
            cut = rng.randrange(0, line.index("#") if not csv else line.rindex(","))
            text = line[:cut]
        else:  # wrong types: the columns of the other format, or shuffled
            line = rng.choice(GOOD_CANDUMP[:2] if csv else GOOD_CSV[1:])
            parts = re.split(r"([ ,#])", line)
            rng.shuffle(parts)
            text = line if rng.random() < 0.5 else "".join(parts)
            if not csv and "#" in text and text.startswith("("):
                text = text.replace("#", "")
            if csv and text.count(",") == 4:
                text = text.replace(",", ";")
        yield (text + rng.choice(["", "\n", "\r\n"])).encode("utf-8", "surrogateescape")


def mixed_inputs(rng, csv):
    """Good lines with bad ones and truncations between them: frames come out, bad lines are counted."""
    good = GOOD_CSV[1:] if csv else GOOD_CANDUMP
    for _ in range(CASES):
        lines = []
        for _ in range(rng.randrange(1, 12)):
            r = rng.random()
            if r < 0.5:
                lines.append(rng.choice(good))
            elif r < 0.8:
                lines.append(garbage_text(rng).replace("\n", " "))
            else:
                g = rng.choice(good)
                lines.append(g[:rng.randrange(len(g))])
        lines.append(rng.choice(good))
        text = "\n".join(lines)
        if rng.random() < 0.5:
            text = text[:rng.randrange(len(text) // 2, len(text) + 1)]  # truncated anywhere
        yield text.encode("utf-8", "surrogateescape")


def assert_clean(r):
    err = r.stderr.decode("utf-8", "replace")
    assert r.returncode in (0, 2), (r.returncode, err)  # never a crash (a negative code is a signal)
    assert "Traceback" not in err and "terminate called" not in err and "Assertion" not in err, err
    return err


def assert_refused(r):
    err = assert_clean(r)
    assert r.returncode == 2, (r.args, err)
    assert len(err.splitlines()) == 1, err
    return err


def summary_counts(err, tool):
    m = re.search(r"(\d+) lines, (\d+) frames .*?, (\d+) bad lines", err)
    assert m, err
    return tuple(int(x) for x in m.groups())


@pytest.mark.parametrize("csv", [False, True], ids=["candump", "csv"])
def test_can_decode_frameless_inputs_are_refused(csv):
    rng = random.Random(SEED + csv)
    fmt = ["--format", "csv" if csv else "candump"]
    for data in frameless_inputs(rng, csv):
        r = run([DECODE, *fmt, "-"], stdin=data)
        err = assert_refused(r)
        assert "no frame" in err, (data, err)
        assert r.stdout == b"", data


@pytest.mark.parametrize("csv", [False, True], ids=["candump", "csv"])
def test_can_decode_mixed_inputs_count_what_they_skip(csv):
    rng = random.Random(SEED + 10 + csv)
    fmt = ["--format", "csv" if csv else "candump"]
    for data in mixed_inputs(rng, csv):
        r = run([DECODE, *fmt, "-"], stdin=data)
        err = assert_clean(r)
        if r.returncode == 2:  # the truncation may have cut every frame
            assert len(err.splitlines()) == 1 and "no frame" in err, err
            continue
        lines, frames, bad = summary_counts(err, "can_decode")
        out = r.stdout.decode().splitlines()
        assert len(out) == frames > 0
        for o in out:
            json.loads(o)
        assert lines == data.count(b"\n") + (0 if data.endswith(b"\n") or not data else 1)
        assert frames + bad <= lines


def test_can_decode_bad_arguments(tmp_path):
    log = os.path.join(PKG, "data", "sample_drive.candump")
    garbage_dbc = tmp_path / "rav4_tss2.dbc"
    garbage_dbc.write_bytes(b"\x00\x01garbage")
    cases = [[], ["--dbc"], ["--format"], ["--format", "7", log], ["--format", "", log], ["--dbc", "", log],
             ["--dbc", "x.dbc", log], ["--dbc", str(garbage_dbc), log], ["--dbc", str(tmp_path), log],
             ["--frobnicate", log], [log, log], ["/nonexistent.candump"], [str(tmp_path)], [""],
             ["--dbc", "rav4_tss2.dbc", "--format", "csv"]]
    for args in cases:
        r = run([DECODE, *args])
        assert_refused(r)
        assert r.stdout == b"", args


def listing(folder):
    return sorted(os.listdir(folder))


@pytest.mark.parametrize("csv", [False, True], ids=["candump", "csv"])
def test_can_to_bag_frameless_inputs_leave_no_file(tmp_path, csv):
    rng = random.Random(SEED + 20 + csv)
    fmt = ["--format", "csv" if csv else "candump"]
    old = tmp_path / "old.bag"
    old.write_bytes(b"the user's bag")
    for i, data in enumerate(frameless_inputs(rng, csv)):
        if i % 3 == 0:  # fewer cases: every can_to_bag start loads the ROS libraries
            assert_refused(run([TO_BAG, *fmt, "-", str(tmp_path / "new.bag")], stdin=data))
            err = assert_refused(run([TO_BAG, *fmt, "--force", "-", str(old)], stdin=data))
            assert "no frame" in err
            assert listing(tmp_path) == ["old.bag"] and old.read_bytes() == b"the user's bag"


def test_can_to_bag_mixed_inputs_write_the_good_frames(tmp_path):
    rng = random.Random(SEED + 30)
    for i, data in enumerate(mixed_inputs(rng, False)):
        if i % 4:
            continue
        out = tmp_path / "x.bag"
        r = run([TO_BAG, "-", str(out)], stdin=data)
        err = assert_clean(r)
        if r.returncode == 2:
            assert listing(tmp_path) == [] and len(err.splitlines()) == 1
            continue
        lines, frames, bad = summary_counts(err, "can_to_bag")
        assert f"/car/can/rx {frames}" in err
        assert listing(tmp_path) == ["x.bag"]
        out.unlink()


def test_can_to_bag_bad_arguments(tmp_path):
    log = tmp_path / "drive.candump"
    log.write_text(GOOD_CANDUMP[0] + "\n")
    old = tmp_path / "old.bag"
    old.write_bytes(b"the user's bag")
    sub = tmp_path / "sub"
    sub.mkdir()
    cases = [[], [str(log)], ["--format"], ["--format", "xml", str(log), str(tmp_path / "a.bag")],
             ["--frobnicate", str(log), str(tmp_path / "a.bag")], [str(log), str(old)],
             [str(log), str(log)], ["--force", str(log), str(log)], [str(log), str(sub)],
             ["--force", str(log), str(sub)], [str(log), str(tmp_path / "a.bag"), "extra"],
             [str(sub), str(tmp_path / "a.bag")], ["/nonexistent.candump", str(tmp_path / "a.bag")],
             [str(log), str(tmp_path / "missing" / "a.bag")], [str(log), "-"], ["", str(tmp_path / "a.bag")]]
    for args in cases:
        assert_refused(run([TO_BAG, *args]))
        assert listing(tmp_path) == ["drive.candump", "old.bag", "sub"], args
        assert old.read_bytes() == b"the user's bag" and log.read_text() == GOOD_CANDUMP[0] + "\n"
        assert listing(sub) == []
