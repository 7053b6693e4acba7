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
import dataclasses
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
CONGESTED_MPH = 45.0         # a station bin below this is congested
# the capacity drop's interval: the head's time gap is fitted per interval of this length
# (30 bins of the station past the head: the 30 s counts' noise averages to a few percent,
# within which the arrivals and the discharge decide whether a queue holds)
HEAD_INTERVAL_S = 900.0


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


INITIAL_STATE_S = 120.0   # the road's state at the start: the stations' mean over the first 2 min


def initial_state(rds, t0, stations):
    """Per station: (density per lane in veh/m, speed in m/s) at the window's start, from the
    station's mean flow and speed over [t0, t0 + INITIAL_STATE_S): k = (q / 4) / v."""
    out = {}
    for mm in stations:
        _, vs = station_series(rds, mm, t0, t0 + INITIAL_STATE_S, rds.speed_mph)
        _, qs = station_series(rds, mm, t0, t0 + INITIAL_STATE_S, rds.volume_veh)
        vs = [v for v in vs if v is not None and v > 0.0]
        qs = [q for q in qs if q is not None]
        if not vs or not qs:
            out[mm] = (0.0, 0.0)
            continue
        v_mps = sum(vs) / len(vs) * MPS_PER_MPH
        q_lane_veh_s = sum(qs) / len(qs) / LANES / 30.0
        out[mm] = (q_lane_veh_s / v_mps, v_mps)
    return out


def boundary_speeds(rds, mm, t0, t1):
    """Per demand interval: the station's mean speed (m/s) when it is congested (below
    CONGESTED_MPH), else None (free flow: vehicles enter as fast as is safe)."""
    n_int = max(1, int(math.ceil((t1 - t0) / DEMAND_INTERVAL_S)))
    out = []
    for i in range(n_int):
        a = t0 + i * DEMAND_INTERVAL_S
        _, vs = station_series(rds, mm, a, min(t1, a + DEMAND_INTERVAL_S), rds.speed_mph)
        vs = [v for v in vs if v is not None]
        mean = sum(vs) / len(vs) if vs else None
        out.append(mean * MPS_PER_MPH if mean is not None and mean < CONGESTED_MPH else None)
    return out


@dataclass
class HumanDriver:
    """SUMO IDM parameters of the human drivers. tau_s, min_gap_m and delta are the IDM's common
    values; head_tau_s, the time gap at the window's queue head, is fitted to the RDS file's
    queue discharge (human_driver); accel_mps2 and the lane-change parameters were chosen by
    the speed field's RMSE (README, "The model"); the rest are SUMO's or common values."""
    tau_s: float = 1.2                 # desired time gap T
    min_gap_m: float = 2.5             # standstill gap s0
    length_m: float = 4.8
    accel_mps2: float = 2.5            # chosen by RMSE among 1.5 and 2.5 (2024-07-08)
    decel_mps2: float = 3.0
    delta: float = 4.0                 # IDM acceleration exponent
    speed_factor_mean: float = 1.0     # desired speed = lane speed x speed factor, drawn per vehicle
    speed_factor_dev: float = 0.1
    speed_factor_min: float = 0.75     # the draw's cut-offs
    speed_factor_max: float = 1.25
    # SUMO's lcAssertive (default 1) of the drivers on the main line and of those entering from
    # an on-ramp, and lcSpeedGain (default 1): chosen by the whole corridor's RMSE (README,
    # "The whole corridor")
    lc_assertive: float = 1.0
    ramp_lc_assertive: float = 3.0
    lc_speed_gain: float = 0.2
    # a ramp driver's lcAssertive once off its acceleration lane (chosen by the same RMSE among
    # 1, 2 and 3: README, "Ramp drivers after the merge"); equal to ramp_lc_assertive: no switch
    merged_lc_assertive: float = 3.0
    # the time gap T of the drivers at the window's queue head, one per HEAD_INTERVAL_S from the
    # window's start (fitted: head_time_gaps_s); None in an interval: no lower capacity than the
    # rest of the road then (no queue at the head, or the discharge above the IDM's own)
    head_tau_s: tuple = ()
    head_interval_s: float = HEAD_INTERVAL_S

    @property
    def head_drop(self):
        """Whether the head has a lower capacity in any interval."""
        return any(t is not None for t in self.head_tau_s)

    @property
    def speed_factor(self):
        """SUMO's speedFactor distribution of the vType."""
        return "normc(%g,%g,%g,%g)" % (self.speed_factor_mean, self.speed_factor_dev, self.speed_factor_min,
                                       self.speed_factor_max)


DESIRED_SPEED_MPS = 70 * MPS_PER_MPH   # the lane speed x the speed factor's mean (1.0)


def idm_spacing_m(v_mps, hd, v0_mps=DESIRED_SPEED_MPS):
    """IDM equilibrium: front-to-front spacing at speed v."""
    r = min(0.9999, v_mps / v0_mps)
    return hd.length_m + (hd.min_gap_m + v_mps * hd.tau_s) / math.sqrt(1.0 - r ** hd.delta)


def idm_capacity_veh_s(hd, v0_mps=DESIRED_SPEED_MPS):
    """Largest equilibrium flow per lane (veh/s) over the speeds below v0."""
    return max(v / idm_spacing_m(v, hd, v0_mps) for v in (v0_mps * i / 2000.0 for i in range(1, 2000)))


def window_mean(rds, mm, t0, t1, table):
    vals = [table[(mm, t)] for t in rds.times_unix if t0 < t <= t1 and (mm, t) in table]
    return sum(vals) / len(vals) if vals else None


def queue_head(rds, t0, t1, stations):
    """The head of the window's queue: the most downstream pair of consecutive stations (u, d)
    whose mean speed over (t0, t1] is congested at u (< CONGESTED_MPH) and free at d; None if
    there is no such pair."""
    st = sorted(stations)   # ascending mm = from downstream to upstream
    for d, u in zip(st, st[1:]):
        vu, vd = window_mean(rds, u, t0, t1, rds.speed_mph), window_mean(rds, d, t0, t1, rds.speed_mph)
        if vu is not None and vd is not None and vu < CONGESTED_MPH <= vd:
            return u, d
    return None


def discharge_flow_veh_s(rds, t0, t1, stations):
    """Queue discharge flow per lane (veh/s): the mean flow over (t0, t1] at the first free
    station downstream of the window's queue head (queue_head). A window without a head in it
    takes the whole file's: the mean flow per lane at a station in every bin in which it is
    free and the station just upstream is congested."""
    head = queue_head(rds, t0, t1, stations)
    if head is not None:
        q = window_mean(rds, head[1], t0, t1, rds.volume_veh)
        if q is not None:
            return q / LANES / 30.0
    st = sorted(rds.stations_mm, reverse=True)
    qs = []
    for t in rds.times_unix:
        for u, d in zip(st, st[1:]):
            vu, vd, qd = rds.speed_mph.get((u, t)), rds.speed_mph.get((d, t)), rds.volume_veh.get((d, t))
            if vu is not None and vd is not None and qd is not None and vu < CONGESTED_MPH <= vd:
                qs.append(qd / LANES / 30.0)
    if len(qs) < 10:
        raise DataError("RDS file %s: fewer than 10 queue-discharge bins; no congestion to fit to" % rds.path)
    return sum(qs) / len(qs)


HEAD_TAU_MAX_S = 10.0   # the largest time gap the head's fit may give (the C++ run refuses above it: sumo_fleet.cpp)


def head_time_gap_s(hd, capacity_veh_s):
    """The time gap T at which the IDM hd (its s0, delta, length) has the equilibrium capacity
    capacity_veh_s per lane (bisection: the capacity falls as T grows); None when hd's own T
    already carries no more than that (no drop to model)."""
    if not (math.isfinite(capacity_veh_s) and capacity_veh_s > 0.0):
        raise DataError("queue discharge flow %r veh/s: not a positive number" % capacity_veh_s)
    if idm_capacity_veh_s(hd) <= capacity_veh_s:
        return None
    lo, hi = hd.tau_s, HEAD_TAU_MAX_S
    if idm_capacity_veh_s(dataclasses.replace(hd, tau_s=hi)) > capacity_veh_s:
        raise DataError("queue discharge flow %.0f veh/h/lane: below the IDM's capacity at a time gap of %g s"
                        % (capacity_veh_s * 3600.0, hi))
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if idm_capacity_veh_s(dataclasses.replace(hd, tau_s=mid)) > capacity_veh_s:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def head_discharge_veh_s(rds, t0, t1, stations, interval_s=HEAD_INTERVAL_S):
    """The queue discharge per lane (veh/s) at the window's queue head (queue_head), per interval
    of interval_s from t0: the mean flow over the interval at the head's downstream station
    while its upstream station is congested (interval mean < CONGESTED_MPH); None while that
    station runs free (the queue has cleared: no drop). An interval without usable bins at
    either station takes the window's discharge (discharge_flow_veh_s). [] without a head."""
    head = queue_head(rds, t0, t1, stations)
    if head is None:
        return []
    u, d = head
    out = []
    for i in range(max(1, int(math.ceil((t1 - t0) / interval_s - 1e-9)))):
        a, b = t0 + i * interval_s, min(t1, t0 + (i + 1) * interval_s)
        vu, qd = window_mean(rds, u, a, b, rds.speed_mph), window_mean(rds, d, a, b, rds.volume_veh)
        if vu is None or qd is None:
            out.append(discharge_flow_veh_s(rds, t0, t1, stations))
        else:
            out.append(qd / LANES / 30.0 if vu < CONGESTED_MPH else None)
    return out


def human_driver(capacities_veh_s, interval_s=HEAD_INTERVAL_S):
    """The human drivers (the rule, written down): the IDM's common values everywhere (HumanDriver's
    T 1.2 s, s0 2.5 m, delta 4), and at the window's queue head, in each interval of interval_s,
    the time gap whose equilibrium capacity is the queue discharge measured in it
    (capacities_veh_s, per interval: head_discharge_veh_s; None: no drop then): the capacity
    drop where and while the real queue discharges."""
    hd = HumanDriver(head_interval_s=interval_s)
    return dataclasses.replace(hd, head_tau_s=tuple(None if c is None else head_time_gap_s(hd, c)
                                                    for c in capacities_veh_s))
