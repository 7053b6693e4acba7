"""Property tests of the two vsl_viz command-line tools (rds_latency, report) on generated bad
input (issue 11): truncated and garbled files, extreme and non-finite numbers, wrong types.

For every generated input the tool must: exit 2; print exactly one line naming the problem
(progress lines aside); raise no exception (no traceback); leave the output folder as it was
(a user's file in it untouched, no partial report, no temporary folder left behind).

Inputs that a mutation may leave valid (a byte flipped inside a float of an uncompressed bag)
are allowed to succeed; then the output must be complete. The generator is seeded
(MW_PROPERTY_SEED, default 11) and bounded (MW_PROPERTY_CASES per family, default 25), so a
failure is reproducible: its message names the case.
Runs with /usr/bin/python3 (rosbag)."""

import contextlib
import io
import os
import random
import re
import resource
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.normpath(os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(PKG, "src"))
from vsl_viz import rds_cli, report  # noqa: E402

SEED = int(os.environ.get("MW_PROPERTY_SEED", "11"))
CASES = int(os.environ.get("MW_PROPERTY_CASES", "25"))
REAL_RDS = os.path.join(PKG, "data", "rds", "2024-07-08.csv")
REPO = os.path.normpath(os.path.join(PKG, "..", ".."))
STACK_BAG = os.path.join(REPO, "bags", "sim_wb_stop_and_go_2024-07-08.bag")
# Progress lines the tools print on stderr while they work (not errors).
PROGRESS = re.compile(r"^(reading |driving virtual probes|estimating )")
SENTINEL = "a user's file: must survive every failed run\n"

# In-process runs share this limit: a broken memory bound fails as MemoryError, not by
# taking the machine's memory.
ADDRESS_SPACE_LIMIT = 3 << 30


@pytest.fixture(autouse=True, scope="module")
def bounded_address_space():
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE_LIMIT, hard))
    yield
    resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


EXTREME_NUMBERS = ["nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e999", "1e-320",
                   "99999999999999999999999", "-0", "0x1F", "1_000", " 5 ", "", "abc", "[]",
                   "null", "\u00bd", "5,5"]


def small_rds_text(n_stations=4, n_bins=12, t0=1720436430.0):
    """A valid RDS file (the layout of data/rds/*.csv), small enough for hundreds of runs."""
    head = ("tdot_milemarker,time_unix_fix," +
            ",".join("lane%d_%s" % (k, q) for k in range(1, 5)
                     for q in ("speed", "volume", "occ")) + ",milemarker")
    rows = [head]
    for s in range(n_stations):
        mm = 60.0 + 0.5 * s
        for b in range(n_bins):
            v = 60.0 - b
            rows.append("%.1f,%.1f," % (mm, t0 + 30 * b) + ",".join(["%.1f,10.0,10.0" % v] * 4)
                        + ",%.2f" % mm)
    return "\n".join(rows) + "\n"


class Outcome:
    def __init__(self, rc, stderr, exc=None):
        self.rc, self.stderr, self.exc = rc, stderr, exc

    def error_lines(self):
        return [ln for ln in self.stderr.splitlines() if ln.strip() and not PROGRESS.match(ln)]


def call(main, argv):
    """main(argv) in this process; an exception escaping it is a traceback for the user."""
    err, out = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            rc = main(argv)
    except SystemExit as e:  # argparse
        rc = e.code
    except BaseException as e:  # noqa: B902 - any escape is the failure under test
        return Outcome(None, err.getvalue(), e)
    return Outcome(rc, err.getvalue())


def prepare_out(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text(SENTINEL)
    (out / "summary.json").write_text("earlier result\n")
    (out / "summary.txt").write_text("earlier result\n")
    return out


def assert_refused(o, out, what):
    assert o.exc is None, "%s: raised %r" % (what, o.exc)
    assert o.rc == 2, "%s: exit %r, stderr %r" % (what, o.rc, o.stderr)
    lines = o.error_lines()
    assert len(lines) == 1, "%s: %d error lines: %r" % (what, len(lines), lines)
    assert ": error: " in lines[0] and "Traceback" not in o.stderr, what
    assert_untouched(out, what)


def assert_untouched(out, what):
    assert (out / "notes.txt").read_text() == SENTINEL, what
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "summary.json", "summary.txt"], what
    assert (out / "summary.json").read_text() == "earlier result\n", what
    assert (out / "summary.txt").read_text() == "earlier result\n", what
    leftovers = [p.name for p in out.parent.iterdir() if ".partial-" in p.name]
    assert not leftovers, "%s: left %s" % (what, leftovers)


# -- rds_latency: the RDS file --------------------------------------------------------------

def mutate_rds(rng, text):
    """One damaged RDS file; every mutation here makes the file unusable."""
    lines = text.splitlines(keepends=True)
    kind = rng.choice(["truncate", "garbage", "binary", "field", "drop_field", "extra_field",
                       "time_far", "nul", "header", "long_line"])
    if kind == "truncate":  # cut inside a data row (never right after a newline)
        k = rng.randrange(1, len(lines))
        cut = rng.randrange(1, len(lines[k]) - 1)
        return kind, "".join(lines[:k]) + lines[k][:cut]
    if kind == "garbage":
        return kind, "".join(chr(rng.randrange(32, 127)) for _ in range(rng.randrange(1, 400)))
    if kind == "binary":
        return kind, bytes(rng.randrange(128, 256) for _ in range(rng.randrange(1, 400)))
    if kind in ("field", "time_far"):
        k = rng.randrange(1, len(lines))
        fields = lines[k].rstrip("\n").split(",")
        if kind == "field":
            col = rng.choice([0, 1, 2, 14])  # tdot label, time, lane-1 speed, milemarker
            bad = rng.choice([e for e in EXTREME_NUMBERS if e not in ("-0", "1e-320")]
                             if col != 2 else
                             ["abc", "[]", "null", "0x1F", "1_000", "nan", "inf", "1e999", "\u00bd"])
            if col == 0:  # the tdot label is not read when milemarker exists: damage both
                fields[14] = bad
            fields[col] = bad
        else:  # on the 30 s grid, far in the future: the grid would need billions of bins
            fields[1] = "%.1f" % (float(fields[1]) + 30 * rng.randrange(10 ** 6, 10 ** 8))
        lines[k] = ",".join(fields) + "\n"
        return kind, "".join(lines)
    if kind == "drop_field":
        k = rng.randrange(1, len(lines))
        lines[k] = lines[k].rsplit(",", 1)[0] + "\n"
        return kind, "".join(lines)
    if kind == "extra_field":
        k = rng.randrange(1, len(lines))
        lines[k] = lines[k].rstrip("\n") + ",1\n"
        return kind, "".join(lines)
    if kind == "nul":
        k = rng.randrange(1, len(lines))
        lines[k] = lines[k][:5] + "\0" + lines[k][5:]
        return kind, "".join(lines)
    if kind == "header":
        return kind, lines[0].replace("time_unix_fix", "time") + "".join(lines[1:])
    k = rng.randrange(1, len(lines))  # long_line: one field of 100 kB
    lines[k] = "x" * 100000 + lines[k]
    return kind, "".join(lines)


def test_rds_latency_refuses_generated_bad_files(tmp_path):
    rng = random.Random(SEED)
    base = small_rds_text()
    out = prepare_out(tmp_path)
    seen = set()
    for case in range(CASES * 4):
        kind, data = mutate_rds(rng, base)
        seen.add(kind)
        p = tmp_path / "bad.csv"
        (p.write_bytes if isinstance(data, bytes) else p.write_text)(data)
        o = call(rds_cli.main, [str(p), "--no-plots", "--out", str(out)])
        assert_refused(o, out, "seed %d case %d (%s)" % (SEED, case, kind))
    assert len(seen) >= 8  # the generator reached most mutation kinds


RDS_OPTIONS = {"--lane": "int", "--probe-every": "float", "--from-mm": "float",
               "--to-mm": "float", "--bag-time-offset": "float", "--plot-probe": "int",
               "--latency": "list"}
BAD_FLOATS = ["nan", "inf", "-inf", "1e308", "-1e308", "abc", "", "1e999"]


def bad_option_value(rng, option):
    """A value of the option outside its documented range, or of the wrong type."""
    if option == "--lane":
        return rng.choice(["0", "5", "-1", "1.5", "abc", "", "99999999999999999999"])
    if option == "--plot-probe":
        return rng.choice(["-1", "1.5", "abc", "", "nan"])
    if option == "--latency":
        return rng.choice(["1e12", "nan", "-5", "abc", ",", "", "3601", "inf",
                           ",".join(str(k) for k in range(30)), "0,,x"])
    if option == "--probe-every":
        return rng.choice(BAD_FLOATS + ["0", "-120", "1e-300", "9", "86401"])
    if option in ("--from-mm", "--to-mm"):
        return rng.choice(BAD_FLOATS + ["-1", "1001"])
    return rng.choice(BAD_FLOATS)  # --bag-time-offset


def test_rds_latency_refuses_generated_bad_options(tmp_path):
    rng = random.Random(SEED + 1)
    p = tmp_path / "good.csv"
    p.write_text(small_rds_text())
    out = prepare_out(tmp_path)
    for case in range(CASES * 2):
        option = rng.choice(sorted(RDS_OPTIONS))
        value = bad_option_value(rng, option)
        o = call(rds_cli.main, [str(p), "--no-plots", "--out", str(out), option + "=" + value])
        assert_refused(o, out, "seed %d case %d: %s=%r" % (SEED + 1, case, option, value))
    # and the same file with good options works (the refusals above are not a broken tool)
    o = call(rds_cli.main, [str(p), "--no-plots", "--quiet", "--out", str(out)])
    assert o.rc == 0 and o.exc is None, o.stderr
    assert (out / "notes.txt").read_text() == SENTINEL
    assert (out / "summary.json").read_text() != "earlier result\n"


def test_rds_latency_out_that_is_a_file_is_kept(tmp_path):
    p = tmp_path / "good.csv"
    p.write_text(small_rds_text())
    user_file = tmp_path / "results"
    user_file.write_text(SENTINEL)
    o = call(rds_cli.main, [str(p), "--no-plots", "--out", str(user_file)])
    assert o.rc == 2 and len(o.error_lines()) == 1 and "not a folder" in o.stderr
    assert user_file.read_text() == SENTINEL


def run_limited(argv, limit_bytes):
    """The installed-style script in a child process with its address space limited."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))
    return subprocess.run(["/usr/bin/python3", os.path.join(PKG, "scripts", "rds_latency")] + argv,
                          capture_output=True, text=True, preexec_fn=limit, timeout=120,
                          env=dict(os.environ, MPLBACKEND="Agg"))


def test_rds_latency_memory_is_bounded_by_the_file_not_its_stamps(tmp_path):
    """The real morning plus one row 2.3 years later on the 30 s grid (issue 11: it tried to
    allocate 14.9 GiB): refused with the row's line, in 1 GiB of address space."""
    with open(REAL_RDS) as fh:
        text = fh.read()
    n_lines = text.count("\n")
    last = text.splitlines()[-1].split(",")
    last[1] = "%.1f" % (float(last[1]) + 30 * 2500000)
    p = tmp_path / "future.csv"
    p.write_text(text + ",".join(last) + "\n")
    r = run_limited([str(p), "--no-plots", "--out", str(tmp_path / "o")], 1 << 30)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 2 and "Traceback" not in r.stderr  # progress + the error
    assert ("line %d" % (n_lines + 1)) in r.stderr and "not one RDS morning" in r.stderr
    assert not (tmp_path / "o").exists()


# -- report: the bag -------------------------------------------------------------------------

def bag_bytes():
    with open(STACK_BAG, "rb") as fh:
        return fh.read()


def mutate_bag(rng, data):
    """(kind, bytes, surely_bad): a damaged copy of a bag the C++ stack recorded."""
    kind = rng.choice(["truncate", "garbage", "flip_chunk", "zero_block", "header"])
    if kind == "truncate":
        return kind, data[:rng.randrange(0, len(data) - 1)], True
    if kind == "garbage":
        return kind, bytes(rng.randrange(256) for _ in range(rng.randrange(0, 5000))), True
    if kind == "header":  # the version line
        return kind, b"#ROSBAG V9.9\n" + data[13:], True
    b = bytearray(data)
    at = rng.randrange(4096, len(b) - 4096)
    for i in range(at, at + rng.randrange(16, 2048)):
        b[i] = (b[i] * 7 + 3) & 0xFF if kind == "flip_chunk" else 0
    return kind, bytes(b), False  # may land in a float of an uncompressed message: still valid


def test_report_refuses_generated_bad_bags(tmp_path):
    rng = random.Random(SEED + 2)
    data = bag_bytes()
    out = prepare_out(tmp_path)
    refused = 0
    for case in range(CASES):
        kind, damaged, surely_bad = mutate_bag(rng, data)
        p = tmp_path / "damaged.bag"
        p.write_bytes(damaged)
        what = "seed %d case %d (%s)" % (SEED + 2, case, kind)
        o = call(report.main, [str(p), "--out", str(out)])
        assert o.exc is None, "%s: raised %r" % (what, o.exc)
        if o.rc == 0 and not surely_bad:  # the damage hit data, not structure: a full report
            for name in ("summary.txt", "mode_shares.csv", "mode_shares.png", "speed.png"):
                assert (out / name).stat().st_size > 0, what
            assert (out / "notes.txt").read_text() == SENTINEL
            (out / "summary.json").write_text("earlier result\n")
            for extra in ("mode_shares.csv", "mode_shares.png", "speed.png", "vpr_minus_vsl.png",
                          "paper_rule_shares.csv", "warnings.csv"):
                if (out / extra).exists():
                    (out / extra).unlink()
            (out / "summary.txt").write_text("earlier result\n")
            continue
        assert_refused(o, out, what)
        refused += 1
    assert refused >= CASES // 2


REPORT_BAD_GAPS = ["nan", "inf", "-inf", "-1", "0", "1e308", "abc", "", "0.001", "3601"]


def test_report_refuses_generated_bad_options(tmp_path):
    rng = random.Random(SEED + 3)
    out = prepare_out(tmp_path)
    for case in range(CASES):
        value = rng.choice(REPORT_BAD_GAPS)
        o = call(report.main, [STACK_BAG, "--out", str(out), "--max-gap-s=" + value])
        assert_refused(o, out, "seed %d case %d: --max-gap-s=%r" % (SEED + 3, case, value))
    user_file = tmp_path / "a_file"
    user_file.write_text(SENTINEL)
    o = call(report.main, [STACK_BAG, "--out", str(user_file)])
    assert o.rc == 2 and len(o.error_lines()) == 1 and "not a folder" in o.stderr
    assert user_file.read_text() == SENTINEL


@pytest.mark.parametrize("tool", ["report", "rds_latency"])
def test_scripts_print_one_line_and_exit_2(tmp_path, tool):
    """The scripts as a user runs them: no traceback from the entry point itself."""
    junk = tmp_path / "junk"
    junk.write_bytes(b"\x89\x00garbage" * 50)
    r = subprocess.run(["/usr/bin/python3", os.path.join(PKG, "scripts", tool), str(junk),
                        "--out", str(tmp_path / "o")], capture_output=True, text=True,
                       timeout=120, env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 2
    errors = [ln for ln in r.stderr.splitlines() if ln and not PROGRESS.match(ln)]
    assert len(errors) == 1 and errors[0].startswith(tool + ": error: "), r.stderr
    assert not (tmp_path / "o").exists()


# -- a failure while writing (disk full) leaves the folder as it was ---------------------------

def test_report_failing_half_way_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    out = prepare_out(tmp_path)

    def disk_full(*_args, **_kw):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(report, "plot_speed", disk_full)  # after the CSV and the first plot
    with pytest.raises(OSError):
        report.write_report(STACK_BAG, str(out), progress_stream=io.StringIO())
    assert_untouched(out, "report, disk full half way")
    fresh = tmp_path / "new_folder"
    with pytest.raises(OSError):
        report.write_report(STACK_BAG, str(fresh), progress_stream=io.StringIO())
    assert not fresh.exists()


def test_rds_latency_failing_half_way_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    from vsl_viz import rds_plots
    p = tmp_path / "good.csv"
    p.write_text(small_rds_text())
    out = prepare_out(tmp_path)

    def disk_full(*_args, **_kw):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(rds_plots, "plot_speed_field", disk_full)  # the last file written
    with pytest.raises(OSError):
        rds_cli.run([str(p), "--quiet", "--out", str(out)])
    assert_untouched(out, "rds_latency, disk full half way")
