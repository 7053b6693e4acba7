#!/usr/bin/env python3
"""Derives the package's data/ files from the public I-24 SMART corridor data.

Usage: derive_data.py SOURCE_DIR OUT_DIR
SOURCE_DIR holds vsl_locations.csv, mm_locations.csv, corridor_polygon.json and
LICENSE.gps2vsl as published with MatthewNice/gps2vsl (MIT). Writes:
  mm_locations.csv     mm,latitude,longitude sorted by mile marker (values unchanged)
  gantries.csv         vsl_id,direction,mile_marker,latitude,longitude: direction is the
                       source's `latitude` column ("e"/"w"), mile_marker its
                       calculated_milemarker, lat/lon interpolated on mm_locations at that
                       mile marker (the source table has no true latitude)
  corridor_polygon.json  the one polygon as [[lon, lat], ...] under "polygon_lon_lat"
  LICENSE.gps2vsl      copied
"""
import bisect
import csv
import json
import shutil
import sys
from pathlib import Path


def main(src: Path, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    with open(src / "mm_locations.csv", newline="") as f:
        rows = [(float(r["mm"]), float(r["latitude"]), float(r["longitude"])) for r in csv.DictReader(f)]
    rows.sort()
    mms = [r[0] for r in rows]
    if len(set(mms)) != len(mms):
        sys.exit("duplicate mile markers in mm_locations.csv")
    with open(out / "mm_locations.csv", "w", newline="") as f:
        f.write("mm,latitude,longitude\n")
        for mm, lat, lon in rows:
            f.write(f"{mm:.2f},{lat:.9f},{lon:.9f}\n")

    def at(mm: float):
        i = bisect.bisect_left(mms, mm)
        if i < len(mms) and abs(mms[i] - mm) < 1e-9:
            return rows[i][1], rows[i][2]
        if i == 0 or i == len(mms):
            sys.exit(f"mile marker {mm} outside mm_locations")
        (m0, la0, lo0), (m1, la1, lo1) = rows[i - 1], rows[i]
        w = (mm - m0) / (m1 - m0)
        return la0 + w * (la1 - la0), lo0 + w * (lo1 - lo0)

    gantries = []
    with open(src / "vsl_locations.csv", newline="") as f:
        for r in csv.DictReader(f):
            direction = r["latitude"].strip().lower()  # the source's quirk: direction here
            if direction not in ("e", "w"):
                sys.exit(f"gantry {r['vsl_id']}: direction {direction!r} is not e/w")
            mm = float(r["calculated_milemarker"])
            lat, lon = at(mm)
            gantries.append((int(r["vsl_id"]), direction, mm, lat, lon, float(r["longitude"])))
    gantries.sort(key=lambda g: (g[1], g[2]))
    worst = max(abs(g[4] - g[5]) for g in gantries)
    with open(out / "gantries.csv", "w", newline="") as f:
        f.write("vsl_id,direction,mile_marker,latitude,longitude\n")
        for g in gantries:
            f.write(f"{g[0]},{g[1]},{g[2]:.2f},{g[3]:.7f},{g[4]:.7f}\n")

    poly = json.load(open(src / "corridor_polygon.json"))
    regions = [r for r in poly["regions"] if r.get("type") == "polygon"]
    if len(regions) != 1:
        sys.exit(f"expected one polygon, found {len(regions)}")
    json.dump({"source": "corridor_polygon.json of MatthewNice/gps2vsl (MIT)",
               "polygon_lon_lat": regions[0]["data"]}, open(out / "corridor_polygon.json", "w"))
    shutil.copy(src / "LICENSE.gps2vsl", out / "LICENSE.gps2vsl")
    print(f"{len(rows)} mile markers {mms[0]:.2f}-{mms[-1]:.2f}, {len(gantries)} gantries "
          f"({sum(g[1] == 'e' for g in gantries)} e, {sum(g[1] == 'w' for g in gantries)} w), "
          f"polygon {len(regions[0]['data'])} points; largest |source longitude - derived| = {worst:.5f} deg")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(Path(sys.argv[1]), Path(sys.argv[2]))
