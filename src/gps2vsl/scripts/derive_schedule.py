#!/usr/bin/env python3
"""Derives a VSL schedule (time_s,gantry_id,mph) from real roadside radar (RDS) speeds.

Usage: derive_schedule.py RDS_CSV GANTRIES_CSV OUT_CSV [--start-unix T] [--duration-s D]

No recording of the deployed VSL feed is public, so this is a DERIVED schedule, not what the
gantries showed. The rule, per 30 s RDS interval and westbound gantry:
  speed = volume-weighted mean of the lane speeds (mph) at the RDS station nearest the
          gantry's mile marker (plain mean of lanes if the volume is 0)
  mph   = clamp(5 * floor(speed / 5), 30, 70)
  a row is written when a gantry's mph changes (and once for every gantry at time_s 0).
Eastbound gantries: the RDS data is westbound only, so they post 70 mph throughout (an
assumption, stated in README.md).
time_s is seconds from --start-unix (default: the first RDS timestamp).
"""
import argparse
import csv
import math
from collections import defaultdict


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("rds_csv")
    p.add_argument("gantries_csv")
    p.add_argument("out_csv")
    p.add_argument("--start-unix", type=float)
    p.add_argument("--duration-s", type=float, default=3600.0)
    a = p.parse_args()
    speeds = defaultdict(dict)  # station mm -> t -> mph
    for r in csv.DictReader(open(a.rds_csv)):
        v, s = [], []
        for lane in range(1, 5):
            try:
                sp, vol = float(r[f"lane{lane}_speed"]), float(r[f"lane{lane}_volume"])
            except ValueError:
                continue
            if math.isfinite(sp) and sp > 0:
                s.append(sp)
                v.append(vol if math.isfinite(vol) else 0.0)
        if not s:
            continue
        mean = sum(x * w for x, w in zip(s, v)) / sum(v) if sum(v) > 0 else sum(s) / len(s)
        speeds[float(r["milemarker"])][float(r["time_unix_fix"])] = mean
    stations = sorted(speeds)
    start = a.start_unix if a.start_unix is not None else min(min(d) for d in speeds.values())
    times = sorted({t for d in speeds.values() for t in d if start <= t < start + a.duration_s})
    rows = []
    for g in csv.DictReader(open(a.gantries_csv)):
        gid, mm = int(g["vsl_id"]), float(g["mile_marker"])
        if g["direction"] == "e":
            rows.append((0.0, gid, 70))
            continue
        station = min(stations, key=lambda s: abs(s - mm))
        last = None
        for t in times:
            sp = speeds[station].get(t)
            if sp is None:
                continue
            mph = int(min(70, max(30, 5 * math.floor(sp / 5))))
            if mph != last:
                rows.append((0.0 if last is None else t - start, gid, mph))
                last = mph
    rows.sort()
    with open(a.out_csv, "w") as f:
        f.write("time_s,gantry_id,mph\n")
        for t, gid, mph in rows:
            f.write(f"{t:.0f},{gid},{mph}\n")
    print(f"{len(rows)} rows, {len(times)} intervals from unix {start:.0f}")


if __name__ == "__main__":
    main()
