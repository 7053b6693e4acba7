#!/usr/bin/env python3
"""Writes bags/gps_i24_wb_eb.bag: a GPS track (sensor_msgs/NavSatFix on /gps/fix, 5 Hz) along
the real I-24 mile-marker line of data/mm_locations.csv. DERIVED from that geometry, not
recorded: positions are interpolated on the mile-marker line, offset 8 m to the right of
travel (the carriageway), with seeded Gaussian noise of 1.5 m per axis.

Timeline (bag time starts at 100 s):
  westbound MM 71.00 -> 53.30 at 30 m/s (enters the corridor polygon at MM 70.54),
    stopping 150 s at MM 61.15 (a jam just past gantry 55), with bad fixes at MM ~66:
    3 NaN fixes, 5 status NO_FIX fixes, 1 fix 8 km away (a jump);
  turns at MM 53.30 (10 s stopped);
  eastbound MM 53.30 -> 71.00 at 30 m/s (leaves the polygon at MM 70.55).
Prints the bag time of each phase; bags/README.md lists them.

Usage (with /usr/bin/python3, ROS on the path):
  make_gps_track_bag.py MM_LOCATIONS_CSV OUT_BAG
"""
import bisect
import csv
import math
import random
import sys

import rosbag
import rospy
from gps2vsl.msg import VslState
from sensor_msgs.msg import NavSatFix, NavSatStatus

RATE_HZ = 5.0
SPEED_MPS = 30.0
MPM = VslState.METERS_PER_MILE  # the message constant: one definition of the unit
T0_S = 100.0
RIGHT_OFFSET_M = 8.0
NOISE_M = 1.5
STOP_MM, STOP_S = 61.15, 150.0
TURN_MM, TURN_S = 53.30, 10.0
START_MM, END_MM = 71.00, 71.00
BAD_AT_MM = 66.0


def main(mm_csv, out_bag):
    rows = sorted((float(r["mm"]), float(r["latitude"]), float(r["longitude"])) for r in csv.DictReader(open(mm_csv)))
    mms = [r[0] for r in rows]

    def at(mm):
        i = min(max(bisect.bisect_right(mms, mm) - 1, 0), len(rows) - 2)
        (m0, a0, o0), (m1, a1, o1) = rows[i], rows[i + 1]
        w = (mm - m0) / (m1 - m0)
        lat, lon = a0 + w * (a1 - a0), o0 + w * (o1 - o0)
        # bearing of increasing mile marker, local flat earth (segments are 16 m)
        dn = (a1 - a0) * 111320.0
        de = (o1 - o0) * 111320.0 * math.cos(math.radians(a0))
        return lat, lon, math.atan2(de, dn)

    rng = random.Random(24)

    def position(mm, eastbound):
        lat, lon, b = at(mm)
        right = b + math.pi / 2 if eastbound else b - math.pi / 2
        n = RIGHT_OFFSET_M * math.cos(right) + rng.gauss(0, NOISE_M)
        e = RIGHT_OFFSET_M * math.sin(right) + rng.gauss(0, NOISE_M)
        return lat + n / 111320.0, lon + e / (111320.0 * math.cos(math.radians(lat)))

    fixes = []  # (t, lat, lon, status)
    t = T0_S
    dt = 1.0 / RATE_HZ
    step_mm = SPEED_MPS * dt / MPM
    phases = {}

    def emit(lat, lon, status=NavSatStatus.STATUS_FIX):
        nonlocal t
        fixes.append((t, lat, lon, status))
        t += dt

    mm = START_MM
    bad_done = stop_done = False
    phases["westbound start"] = t
    while mm > TURN_MM:
        if not bad_done and mm <= BAD_AT_MM:
            phases["bad fixes"] = t
            for _ in range(3):
                emit(float("nan"), float("nan"))
            for _ in range(5):
                lat, lon = position(mm, False)
                emit(lat, lon, NavSatStatus.STATUS_NO_FIX)
            lat, lon, _ = at(mm - 5.0)
            emit(lat, lon)  # 8 km away
            bad_done = True
        if not stop_done and mm <= STOP_MM:
            phases["stop start"] = t
            for _ in range(int(STOP_S * RATE_HZ)):
                emit(*position(mm, False))
            phases["stop end"] = t
            stop_done = True
        emit(*position(mm, False))
        mm -= step_mm
    phases["turn"] = t
    for _ in range(int(TURN_S * RATE_HZ)):
        emit(*position(TURN_MM, True))
    mm = TURN_MM
    phases["eastbound start"] = t
    while mm < END_MM:
        emit(*position(mm, True))
        mm += step_mm
    phases["end"] = t

    with rosbag.Bag(out_bag, "w") as bag:
        for seq, (ts, lat, lon, status) in enumerate(fixes):
            m = NavSatFix()
            m.header.seq = seq
            m.header.stamp = rospy.Time.from_sec(ts)
            m.header.frame_id = "gps"
            m.status.status = status
            m.status.service = NavSatStatus.SERVICE_GPS
            m.latitude, m.longitude, m.altitude = lat, lon, 180.0
            m.position_covariance = [NOISE_M ** 2, 0, 0, 0, NOISE_M ** 2, 0, 0, 0, 4 * NOISE_M ** 2]
            m.position_covariance_type = NavSatFix.COVARIANCE_TYPE_APPROXIMATED
            bag.write("/gps/fix", m, m.header.stamp)
    print(f"{len(fixes)} fixes, bag time {T0_S:.1f}-{t:.1f} s")
    for k, v in phases.items():
        print(f"  {k}: {v:.1f} s (offset {v - T0_S:.1f} s)")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
