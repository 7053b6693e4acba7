#!/usr/bin/env python3
"""Decoder throughput of the generated C++ codec against cantools, on the same frames, in the
same run, and the ratio (target >= 200x).

  .venv/bin/python src/can_to_ros/bench/compare_cantools.py [--log FILE] [--bench PATH]

The C++ side is can_to_ros_decode_benchmark (Google Benchmark, built by scripts/build.sh);
the cantools side decodes the same frames (every signal, scaling on, choices off) with
Database.decode_message, the way a Python post-processing script would.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import cantools

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.dirname(HERE)


def read_candump(path):
    frames = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) < 3 or "#" not in parts[2]:
                continue
            fid, data = parts[2].split("#", 1)
            frames.append((int(fid, 16), bytes.fromhex(data)))
    return frames


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", default=os.path.join(PKG, "data", "sample_drive.candump"))
    ap.add_argument("--dbc", default=os.path.join(PKG, "dbc", "rav4_tss2.dbc"))
    ap.add_argument("--bench", default=None, help="path of can_to_ros_decode_benchmark")
    ap.add_argument("--cantools-seconds", type=float, default=2.0)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    bench = a.bench
    if bench is None:
        root = os.path.abspath(os.path.join(PKG, "..", ".."))
        bench = os.path.join(os.environ.get("MW_DEVEL_DIR", os.path.join(root, "devel")),
                             "lib", "can_to_ros", "can_to_ros_decode_benchmark")
    if not os.access(bench, os.X_OK):
        sys.exit(f"compare_cantools: {bench} not built (bash scripts/build.sh)")

    frames = read_candump(a.log)
    db = cantools.database.load_file(a.dbc)
    known = {m.frame_id: m for m in db.messages}
    radar = sum(1 for fid, _ in frames if 0x180 <= fid < 0x1A0)
    print(f"frames: {len(frames)} from {os.path.basename(a.log)} ({100.0 * radar / len(frames):.0f} % radar)")

    def cantools_fps(seconds):
        # decode every frame (unknown ids and wrong lengths skipped, as the C++ does)
        t0 = time.perf_counter()
        passes = 0
        while True:
            for fid, data in frames:
                m = known.get(fid)
                if m is None or len(data) != m.length:
                    continue
                m.decode(data, decode_choices=False, scaling=True)
            passes += 1
            if time.perf_counter() - t0 >= seconds:
                break
        return passes * len(frames) / (time.perf_counter() - t0)

    def cpp_fps():
        out = subprocess.run([bench, "--log", a.log, "--benchmark_format=json", "--benchmark_min_time=0.5"],
                             capture_output=True, text=True, check=True)
        return {b["name"]: b["items_per_second"] for b in json.loads(out.stdout)["benchmarks"]}

    # Alternate the two, several rounds, and keep each side's best: on a shared machine the best
    # of a few runs is the least disturbed measurement of each.
    best_py, best_cpp = 0.0, {}
    for r in range(a.rounds):
        py = cantools_fps(a.cantools_seconds)
        cpp = cpp_fps()
        best_py = max(best_py, py)
        for k, v in cpp.items():
            best_cpp[k] = max(best_cpp.get(k, 0.0), v)
        print(f"round {r + 1}: cantools {py:,.0f} frames/s, C++ typed dispatch {cpp['BM_TypedDispatch']:,.0f} "
              f"frames/s ({cpp['BM_TypedDispatch'] / py:,.0f} x)")
    print(f"best of {a.rounds}: cantools {cantools.__version__}: {best_py:,.0f} frames/s")
    ok = True
    for name, fps in best_cpp.items():
        ratio = fps / best_py
        print(f"C++ {name:<18} {fps:,.0f} frames/s  = {ratio:,.0f} x cantools")
        if name == "BM_TypedDispatch" and ratio < 200:
            ok = False
    print("target >= 200x (typed dispatch):", "met" if ok else "NOT met")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
