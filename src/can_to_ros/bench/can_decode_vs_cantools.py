#!/usr/bin/env python3
"""can_decode (whole process: log -> JSON lines) against a cantools script doing the same job
(bench/cantools_decode.py), in the same run, on a radar-heavy candump log it builds; prints both
rates and the ratio (target >= 20x, goal 50x). With --can-to-bag it also times can_to_bag on the
same log (log -> bag with every topic and /car/can/rx).

  .venv/bin/python src/can_to_ros/bench/can_decode_vs_cantools.py [--lines 200000] [--rounds 3]

The log is the bundled sample drive (69 % radar frames, the car's mix) repeated with shifted
times up to --lines lines. Each side writes its JSON lines to a file in a temporary folder; the
rate is frames / wall time of the whole process (start, DBC load, parse, decode, format, write).
The two are alternated and each side's best round is kept (the least disturbed measurement on a
shared machine).
"""
import argparse
import os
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
    with open(out_path, "w") as out:
        t0 = time.perf_counter()
        r = subprocess.run(cmd, stdout=out, stderr=subprocess.PIPE, text=True)
        dt = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"bench: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    return dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    devel = os.environ.get("MW_DEVEL_DIR", os.path.join(ROOT, "devel"))
    ap.add_argument("--lines", type=int, default=200000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--dbc", default=os.path.join(PKG, "dbc", "rav4_tss2.dbc"))
    ap.add_argument("--can-decode", default=os.path.join(devel, "lib", "can_to_ros", "can_decode"))
    ap.add_argument("--can-to-bag", nargs="?", const=os.path.join(devel, "lib", "can_to_ros", "can_to_bag"),
                    help="also time can_to_bag (path; default the devel one)")
    ap.add_argument("--keep", help="folder to keep the log and outputs in")
    a = ap.parse_args()
    for exe in [a.can_decode] + ([a.can_to_bag] if a.can_to_bag else []):
        if not os.access(exe, os.X_OK):
            sys.exit(f"bench: {exe} not built (bash scripts/build.sh)")
    tmp = a.keep or tempfile.mkdtemp(prefix="can_decode_bench_")
    os.makedirs(tmp, exist_ok=True)
    log = os.path.join(tmp, "radar_heavy.candump")
    n, radar = build_log(log, a.lines)
    print(f"log: {n:,} lines, {100.0 * radar / n:.0f} % radar frames ({log})")
    ref = [sys.executable, os.path.join(HERE, "cantools_decode.py"), a.dbc, log]
    cpp = [a.can_decode, "--dbc", os.path.basename(a.dbc), log]
    best_py = best_cpp = best_bag = float("inf")
    for r in range(a.rounds):
        py = timed(ref, os.path.join(tmp, "cantools.jsonl"))
        cc = timed(cpp, os.path.join(tmp, "can_decode.jsonl"))
        best_py, best_cpp = min(best_py, py), min(best_cpp, cc)
        line = f"round {r + 1}: cantools script {n / py:,.0f} frames/s, can_decode {n / cc:,.0f} frames/s ({py / cc:.1f}x)"
        if a.can_to_bag:
            bag = os.path.join(tmp, "out.bag")
            if os.path.exists(bag):
                os.remove(bag)
            bb = timed([a.can_to_bag, log, bag], os.devnull)
            best_bag = min(best_bag, bb)
            line += f", can_to_bag {n / bb:,.0f} frames/s"
        print(line)
    ratio = best_py / best_cpp
    print(f"best of {a.rounds}: cantools script {n / best_py:,.0f} frames/s, can_decode {n / best_cpp:,.0f} frames/s")
    print(f"ratio: {ratio:.1f}x (target >= 20x: {'met' if ratio >= 20 else 'NOT met'}; goal 50x: "
          f"{'met' if ratio >= 50 else 'not met'})")
    if a.can_to_bag:
        print(f"can_to_bag: {n / best_bag:,.0f} frames/s ({best_bag:.2f} s for {n:,} frames)")
    return 0 if ratio >= 20 else 1


if __name__ == "__main__":
    sys.exit(main())
