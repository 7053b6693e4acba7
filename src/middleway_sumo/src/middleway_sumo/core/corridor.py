"""The I-24 westbound corridor from the project's tables: RDS stations and their 30 s bins
(vsl_viz/data/rds, real), the westbound gantries (gps2vsl/data/gantries.csv, real positions).

Coordinates: x_m is the distance travelled westbound from MM_START (70.1): x = (70.1 - mm) *
1609.344. The road is modelled straight (the real curvature does not change a 1-D flow).

Ramp rule (written down; RAMP_THRESHOLD_VEH_H): between two consecutive stations u (upstream)
and d, the mean over the window of the total volume difference dq = q_d - q_u (veh/h, four
lanes) says whether flow enters (dq > threshold: an on-ramp) or leaves (dq < -threshold: an
off-ramp) between them; the ramp is placed half way. An on-ramp's flow in each 5 min interval
is max(0, dq) of that interval; an off-ramp takes the share -dq/q_u of the window (clamped to
[0, 0.5]). Differences below the threshold are taken as detector error (the stations do not
conserve volume to better than that); the real ramp positions are not in the project's data.
"""
import csv
import math
from dataclasses import dataclass, field

from gps2vsl.msg import VslState  # the constants' one Python definition (= middleway_common/units.h)

METERS_PER_MILE = VslState.METERS_PER_MILE
MPS_PER_MPH = VslState.MPS_PER_MPH
MM_START = 70.1
MM_END = 53.3
LANES = 4
RAMP_THRESHOLD_VEH_H = 250.0
DEMAND_INTERVAL_S = 300.0
CDT_OFFSET_S = -5 * 3600.0   # the corridor's local time in July (CDT = UTC-5)


class DataError(Exception):
    """Bad input data: one line saying which file and what."""


def mm_to_x(mm):
    return (MM_START - mm) * METERS_PER_MILE


def x_to_mm(x_m):
    return MM_START - x_m / METERS_PER_MILE


@dataclass
class Rds:
    path: str
    stations_mm: list           # ascending mile marker
    times_unix: list            # ascending bin end times
    speed_mph: dict             # (mm, t) -> lane-mean speed (valid lanes), missing if none
    volume_veh: dict            # (mm, t) -> 4-lane volume per 30 s bin (valid lanes only)
    skipped: dict = field(default_factory=dict)

    @property
    def day(self):
        import datetime
        return datetime.datetime.utcfromtimestamp(self.times_unix[0] + CDT_OFFSET_S).strftime("%Y-%m-%d")


def load_rds(path):
    """Reads an RDS file (layout in vsl_viz/data/rds/PROVENANCE.md). A lane speed that is
    empty, <= 0 or > 100 mph is unusable (counted in skipped), as in middleway_sim's rule."""
    need = ["milemarker", "time_unix_fix"] + ["lane%d_%s" % (i, k) for i in range(1, 5) for k in ("speed", "volume")]
    speed, volume = {}, {}
    skipped = {"bad_lane_speed": 0, "bad_row": 0}
    try:
        f = open(path, newline="")
    except OSError as e:
        raise DataError("cannot read RDS file %s: %s" % (path, e.strerror))
    with f:
        reader = csv.DictReader(f)
        missing = [c for c in need if c not in (reader.fieldnames or [])]
        if missing:
            raise DataError("RDS file %s: missing columns %s" % (path, ",".join(missing)))
        for row in reader:
            try:
                mm = round(float(row["milemarker"]), 2)
                t = float(row["time_unix_fix"])
            except (TypeError, ValueError):
                skipped["bad_row"] += 1
                continue
            if not (math.isfinite(mm) and math.isfinite(t)):
                skipped["bad_row"] += 1
                continue
            sp, vol = [], 0.0
            for i in range(1, 5):
                try:
                    s = float(row["lane%d_speed" % i])
                    v = float(row["lane%d_volume" % i])
                except (TypeError, ValueError):
                    skipped["bad_lane_speed"] += 1
                    continue
                if not (0.0 < s <= 100.0) or not (0.0 <= v < 1e4):
                    skipped["bad_lane_speed"] += 1
                    continue
                sp.append(s)
                vol += v
            if sp:
                speed[(mm, t)] = sum(sp) / len(sp)
                # lanes missing: scale the volume to four lanes
                volume[(mm, t)] = vol * LANES / len(sp)
    if not speed:
        raise DataError("RDS file %s: no usable rows" % path)
    stations = sorted({k[0] for k in speed if MM_END - 0.01 <= k[0] <= MM_START + 0.01})
    times = sorted({k[1] for k in speed})
    if len(stations) < 2 or len(times) < 2:
        raise DataError("RDS file %s: fewer than 2 stations or bins in MM %.1f-%.1f" % (path, MM_END, MM_START))
    return Rds(path, stations, times, speed, volume, skipped)


def station_series(rds, mm, t0, t1, table):
    """Values of a station in [t0, t1), missing bins filled by the nearest valid bin."""
    ts = [t for t in rds.times_unix if t0 <= t < t1]
    vals = [table.get((mm, t)) for t in ts]
    known = [(i, v) for i, v in enumerate(vals) if v is not None]
    if not known:
        return ts, [None] * len(ts)
    out = []
    for i, v in enumerate(vals):
        if v is None:
            v = min(known, key=lambda kv: abs(kv[0] - i))[1]
        out.append(v)
    return ts, out


def load_westbound_gantries(path):
    out = []
    try:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                if row.get("direction", "").strip().lower() == "w":
                    out.append((int(row["vsl_id"]), float(row["mile_marker"])))
    except (OSError, KeyError, ValueError) as e:
        raise DataError("gantry table %s: %s" % (path, e))
    out = [(g, mm) for g, mm in out if MM_END <= mm <= MM_START]
    if not out:
        raise DataError("gantry table %s: no westbound gantry in MM %.1f-%.1f" % (path, MM_END, MM_START))
    return sorted(out, key=lambda g: -g[1])  # in the direction of travel


@dataclass
class Ramp:
    kind: str          # "on" or "off"
    mm: float          # position
    upstream_mm: float
    downstream_mm: float
    flows_veh_h: list = field(default_factory=list)  # on: per demand interval
    share: float = 0.0                               # off: share of the mainline leaving


def derive_ramps(rds, t0, t1, stations):
    """The ramp rule of the module docstring over the window [t0, t1) and the given stations
    (ascending mm; travel goes from the highest to the lowest)."""
    n_int = max(1, int(math.ceil((t1 - t0) / DEMAND_INTERVAL_S)))
    def flows(mm):
        ts, vals = station_series(rds, mm, t0, t1, rds.volume_veh)
        per = [[] for _ in range(n_int)]
        for t, v in zip(ts, vals):
            if v is not None:
                per[min(n_int - 1, int((t - t0) // DEMAND_INTERVAL_S))].append(v * 120.0)  # per 30 s -> per h
        return [sum(p) / len(p) if p else 0.0 for p in per]
    q = {mm: flows(mm) for mm in stations}
    ramps = []
    down = sorted(stations, reverse=True)
    for u, d in zip(down, down[1:]):
        dq = [a - b for a, b in zip(q[d], q[u])]
        mean_dq = sum(dq) / len(dq)
        mean_qu = sum(q[u]) / len(q[u])
        mid = round((u + d) / 2.0, 3)
        if mean_dq > RAMP_THRESHOLD_VEH_H:
            ramps.append(Ramp("on", mid, u, d, flows_veh_h=[max(0.0, x) for x in dq]))
        elif mean_dq < -RAMP_THRESHOLD_VEH_H and mean_qu > 0:
            ramps.append(Ramp("off", mid, u, d, share=min(0.5, max(0.0, -mean_dq / mean_qu))))
    return ramps, q
