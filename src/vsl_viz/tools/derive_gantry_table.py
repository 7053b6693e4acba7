#!/usr/bin/python3
"""Derives src/vsl_viz/data/gantries.csv from gps2vsl's vsl_locations.csv and mm_locations.csv.

usage: derive_gantry_table.py VSL_LOCATIONS_CSV MM_LOCATIONS_CSV > gantries.csv

vsl_locations.csv's `latitude` column holds the direction ("e"/"w"), not a latitude; the
gantry's true position is its calculated_milemarker located on the mile-marker line of
mm_locations.csv (0.01 mile rows), interpolated linearly between the two nearest rows.
"""
import bisect
import csv
import sys


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    with open(argv[2], newline="") as f:
        rows = sorted((float(r["mm"]), float(r["latitude"]), float(r["longitude"]))
                      for r in csv.DictReader(f))
    mms = [r[0] for r in rows]

    def locate(mm):
        i = bisect.bisect_left(mms, mm)
        if i == 0 or i == len(mms):
            raise SystemExit(f"mile marker {mm} outside mm_locations ({mms[0]}..{mms[-1]})")
        (m0, la0, lo0), (m1, la1, lo1) = rows[i - 1], rows[i]
        w = (mm - m0) / (m1 - m0)
        return la0 + w * (la1 - la0), lo0 + w * (lo1 - lo0)

    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(["vsl_id", "direction", "mile_marker", "latitude_deg", "longitude_deg"])
    with open(argv[1], newline="") as f:
        gantries = sorted(csv.DictReader(f), key=lambda r: (r["latitude"], float(r["calculated_milemarker"])))
    for r in gantries:
        direction = r["latitude"].strip().lower()  # the table's quirk: direction in `latitude`
        if direction not in ("e", "w"):
            raise SystemExit(f"gantry {r['vsl_id']}: unknown direction {direction!r}")
        mm = float(r["calculated_milemarker"])
        lat, lon = locate(mm)
        out.writerow([int(r["vsl_id"]), direction, f"{mm:.2f}", f"{lat:.7f}", f"{lon:.7f}"])


if __name__ == "__main__":
    main(sys.argv)
