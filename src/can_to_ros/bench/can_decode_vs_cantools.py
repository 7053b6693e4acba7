#!/usr/bin/env python3
"""can_decode (whole process: log -> JSON lines) against a cantools script doing the same job
(bench/cantools_decode.py), in the same run, on a radar-heavy candump log it builds; prints both
rates and the ratio (target >= 20x, goal 50x). With --can-to-bag [PATH ...] it also times
can_to_bag on the same log (log -> bag with every topic and /car/can/rx), each PATH given (e.g.
an older build next to the new one; a PATH may carry options: "devel/lib/can_to_ros/can_to_bag --lz4").

  .venv/bin/python src/can_to_ros/bench/can_decode_vs_cantools.py [--lines 200000] [--rounds 5]

The log is the bundled sample drive (69 % radar frames, the car's mix) repeated with shifted
times up to --lines lines. Each side writes its JSON lines to a new file in a temporary folder
(--stdout-to /dev/null to leave the file system out); the rate is frames / wall time of the
whole process (start, DBC load, parse, decode, format, write), and the CPU time (user + sys)
is printed beside it. The two are alternated and each side's best round is kept (the least
disturbed measurement on a shared machine). The outputs are compared: the same number of lines,
and the first 2,000 equal as JSON.
"""
import argparse
import json
import math
import os
import resource
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.dirname(HERE)
ROOT = os.path.abspath(os.path.join(PKG, "..", ".."))


def build_log(path, lines):
    sample = open(os.path.join(PKG, "data", "sample_drive.candump")).read().splitlines()
    t0 = float(sample[0][1:sample[0].index(")")])
    span = float(sample[-1][1:sample[-1].index(")")]) - t0 + 0.001
    n = radar = 0
    with open(path, "w") as f:
        k = 0
        while n < lines:
            for line in sample:
                if n == lines:
                    break
                close = line.index(")")
                t = float(line[1:close]) + k * span
                f.write(f"({t:.6f}){line[close + 1:]}\n")
                radar += " can1 " in line
                n += 1
            k += 1
    return n, radar


def timed(cmd, out_path):
    """(wall s, CPU s) of one run of cmd with stdout to out_path (created anew)."""
    if out_path != os.devnull and os.path.exists(out_path):
        os.remove(out_path)
    with open(out_path, "w") as out:
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        r = subprocess.run(cmd, stdout=out, stderr=subprocess.PIPE, text=True)
        dt = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(f"bench: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    return dt, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def same_values(a, b):
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_values(a[k], b[k]) for k in a)
    return a == b


def compare_outputs(a_path, b_path, n_check=2000):
    with open(a_path) as a, open(b_path) as b:
        la, lb = a.read().splitlines(), b.read().splitlines()
    if len(la) != len(lb):
        sys.exit(f"bench: the outputs differ in length: {len(la)} vs {len(lb)} lines")
    for i, (x, y) in enumerate(zip(la[:n_check], lb[:n_check])):
        if not same_values(json.loads(x), json.loads(y)):
            sys.exit(f"bench: the outputs differ at line {i + 1}:\n  {x}\n  {y}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    devel = os.environ.get("MW_DEVEL_DIR", os.path.join(ROOT, "devel"))
    ap.add_argument("--lines", type=int, default=200000)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--stdout-to", choices=["file", os.devnull], default="file")
    ap.add_argument("--dbc", default=os.path.join(PKG, "dbc", "rav4_tss2.dbc"))
    ap.add_argument("--can-decode", default=os.path.join(devel, "lib", "can_to_ros", "can_decode"))
    ap.add_argument("--can-to-bag", nargs="*", help="also time can_to_bag (paths; none: the devel one)")
    ap.add_argument("--keep", help="folder to keep the log and outputs in")
    a = ap.parse_args()
    if a.can_to_bag is not None and not a.can_to_bag:
        a.can_to_bag = [os.path.join(devel, "lib", "can_to_ros", "can_to_bag")]
    bags = a.can_to_bag or []
    for exe in [a.can_decode] + [shlex.split(b)[0] for b in bags]:
        if not os.access(exe, os.X_OK):
            sys.exit(f"bench: {exe} not built (bash scripts/build.sh)")
    tmp = a.keep or tempfile.mkdtemp(prefix="can_decode_bench_")
    os.makedirs(tmp, exist_ok=True)
    log = os.path.join(tmp, "radar_heavy.candump")
    n, radar = build_log(log, a.lines)
    print(f"log: {n:,} lines, {100.0 * radar / n:.0f} % radar frames ({log})")
    ref = [sys.executable, os.path.join(HERE, "cantools_decode.py"), a.dbc, log]
    cpp = [a.can_decode, "--dbc", os.path.basename(a.dbc), log]
    out = (lambda name: os.path.join(tmp, name)) if a.stdout_to == "file" else (lambda name: os.devnull)
    best = {"py": (math.inf, 0), "cpp": (math.inf, 0)}
    best_bag = {b: (math.inf, 0) for b in bags}
    for r in range(a.rounds):
        py = timed(ref, out("cantools.jsonl"))
        cc = timed(cpp, out("can_decode.jsonl"))
        best["py"], best["cpp"] = min(best["py"], py), min(best["cpp"], cc)
        line = (f"round {r + 1}: cantools script {n / py[0]:,.0f} frames/s, can_decode {n / cc[0]:,.0f} frames/s "
                f"({py[0] / cc[0]:.1f}x wall, {py[1] / cc[1]:.1f}x CPU)")
        for k, exe in enumerate(bags):
            bag = os.path.join(tmp, f"out{k}.bag")
            if os.path.exists(bag):
                os.remove(bag)
            bb = timed(shlex.split(exe) + [log, bag], os.devnull)
            best_bag[exe] = min(best_bag[exe], bb)
            line += f", can_to_bag[{k}] {n / bb[0]:,.0f} frames/s"
        print(line, flush=True)
    if a.stdout_to == "file":
        compare_outputs(out("cantools.jsonl"), out("can_decode.jsonl"))
        print("outputs: same line count, first 2,000 lines equal as JSON")
    (pw, pc), (cw, ccpu) = best["py"], best["cpp"]
    print(f"best of {a.rounds} (stdout to {a.stdout_to}): cantools script {n / pw:,.0f} frames/s "
          f"({pw:.2f} s wall, {pc:.2f} s CPU), can_decode {n / cw:,.0f} frames/s ({cw:.3f} s wall, {ccpu:.3f} s CPU)")
    ratio = pw / cw
    print(f"ratio: {ratio:.1f}x wall ({pc / ccpu:.1f}x CPU); target >= 20x: {'met' if ratio >= 20 else 'NOT met'}, "
          f"goal 50x: {'met' if ratio >= 50 else 'not met'}")
    for k, exe in enumerate(bags):
        w, c = best_bag[exe]
        print(f"can_to_bag[{k}] {exe}: {n / w:,.0f} frames/s ({w:.2f} s wall, {c:.2f} s CPU)")
    if not a.keep:
        shutil.rmtree(tmp)
    return 0 if ratio >= 20 else 1


if __name__ == "__main__":
    sys.exit(main())
