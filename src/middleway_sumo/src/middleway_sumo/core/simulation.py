"""One run: the corridor window in SUMO (libsumo, in process, 0.1 s steps) with a share p of
the inflow driven by MiddlewayPipeline at 10 Hz. Returns the run's metrics (one table row).

Per step, Python makes four kinds of libsumo call: the step, one fetch of every vehicle's
variable subscription (position, speed, acceleration, road; for the controlled vehicles also
SUMO's leader and follower), one call of the C++ fleet (middleway_sim.fleet: each controlled
vehicle's radar view by middleway_sim's RadarModel, lead, posted limit, MiddlewayPipeline cycle
and metrics), and one setSpeed per controlled vehicle."""
import bisect
import csv
import math
import zlib
import os
import time
from dataclasses import dataclass

from . import corridor as C
from .env import setup, sumo_binary
from .network import Network
from .radar import lead_max_range_m

STEP_S = 0.1
RADAR_PERIOD_S = 0.05          # the TSS2 radar's 20 Hz: two cycles per 0.1 s step
SAMPLE_PERIOD_S = 1.0          # metrics sampling
STYLES = {"normal": 0, "sport": 1, "eco": 2}   # VehicleState.drive_mode values
SET_SPEED_MPS = 32.0           # ASSUMED driver set speed (the deployment's cap)
PAPER_RULE_TOL_MPS = 0.5       # paper's figure rule: |v - v_vsl| <= tol is "at" the limit
HARD_BRAKE_MPS2 = -3.0
STATION_HALF_WIDTH_M = 50.0    # simulated station speed: vehicles within +-50 m of the station
MIN_GAP_M = 2.5                # the controlled vType's minGap (network.Network._vtypes, middleway_d)
HEADWAY_MIN_SPEED_MPS = 1.0    # time headway only counted above this speed
FOLLOWER_RANGE_M = 60.0        # "directly behind": SUMO's follower within this distance
# Where a lane ends on a vehicle's route (an acceleration lane; the main edge before its own
# off-ramp) the merge or exit is the driver's, not the ACC's: SUMO's own checks on (safe
# speed to the leader and to the lane's end, accel/decel bounds), the fleet's command an
# upper bound. With speed mode 0 there, a controlled vehicle that finds no gap drives on to
# the lane's end and SUMO stops it dead there (32 -> 0 m/s within a step), which its
# follower cannot avoid at the ACC's -3.5 m/s^2 (README "Collisions: who and why").
SPEED_MODE_BARRIER = 0         # all of SUMO's checks off: the barrier keeps the gap
SPEED_MODE_MERGE = 31          # all of SUMO's checks on
# The driver supervises the ACC: once the forward-collision warning has been on for
# middleway_sim's FleetConfig::driver_reaction_s (1.0 s, defined there, ASSUMED: a brake
# reaction time to an alert on the order of 1 s), the fleet reports the car in fleet.drivers and
# SUMO's own driver model drives it (its car following, braking up to emergencyDecel) until the
# warning goes off. Without it, humans cutting in with lcAssertive 3 in front of a controlled
# car leave gaps no ACC braking (-3.5 m/s^2) closes.
LF_SAMPLE_EVERY = 50           # steps between two timings of the leader/follower searches
# The cost timers: this process's CPU time, so the costs (and their ratio) do not count the
# time other processes on a shared machine hold the core.
CLOCK = time.process_time
PROGRESS_EVERY = 600           # steps between two progress calls (one simulated minute)


@dataclass
class RunConfig:
    rds: str
    gantries: str
    schedule: str                # feed-server CSV (time_s unix, gantry_id, mph) from derive_vsl_schedule
    penetration: float
    style: str
    seed: int
    work_dir: str
    start_unix: float = None     # default: the file's first bin
    duration_s: float = None     # default: to the file's end
    mm_hi: float = C.MM_START
    mm_lo: float = C.MM_END
    record_stations: bool = False
    # benchmark only: after the run, this many steps (in blocks, alternately with and without
    # the vehicles' subscriptions) time SUMO's step alone and the subscriptions' share of it
    reference_steps: int = 0


def load_schedule(path):
    sched = {}
    try:
        with open(path, newline="") as f:
            for row in csv.reader(f):
                if not row or row[0].startswith("#") or row[0] == "time_s":
                    continue
                t, g, mph = float(row[0]), int(row[1]), float(row[2])
                sched.setdefault(g, []).append((t, mph))
    except (OSError, ValueError, IndexError) as e:
        raise C.DataError("VSL schedule %s: %s" % (path, e))
    for g in sched:
        sched[g].sort()
    return sched


class Metrics:
    """The all-vehicle metrics (sampled at 1 Hz) and the run's counts; the controlled vehicles'
    per-step metrics are the fleet's (FleetMetrics, the same rules in C++)."""

    def __init__(self):
        self.all_samples = 0
        self.all_compliant = 0
        self.all_limited = 0
        self.all_speed_sum = 0.0
        self.collisions = 0
        self.arrived_end = 0
        self.travel_times = []
        self.seg = {}            # 1 km segment -> [n, sum, sum of squares] of sampled speeds
        self.teleports = 0
        self.ctrl = None         # the fleet's metrics at the end


class PostedLimits:
    """The posted limit of each gantry (sorted by x) at a time, in m/s (NaN: none yet)."""

    def __init__(self, sched, gantry_ids):
        import numpy as np
        self.np = np
        self.rows = [sched.get(g, []) for g in gantry_ids]
        self.times = [[t for t, _ in r] for r in self.rows]

    def at(self, t_unix):
        out = self.np.full(len(self.rows), math.nan)
        for i, (ts, rows) in enumerate(zip(self.times, self.rows)):
            j = bisect.bisect_right(ts, t_unix) - 1   # the last change at or before t (posted_mph's rule)
            if j >= 0:
                out[i] = rows[j][1] * C.MPS_PER_MPH
        return out


def make_fleet(traci, tc, drive_mode, leftmost_lane_id, visible_roads="m:", sampled_roads="m"):
    """The C++ fleet (middleway_sim.fleet): radar model + MiddlewayPipeline per controlled vehicle.
    The lane geometry (width, lateral position of the leftmost lane) is read from the network.
    The radar sees the vehicles on roads whose id starts with one of visible_roads (the main
    line "m..." and junctions ":...", not the ramps); the 1 Hz metrics sample sampled_roads."""
    from middleway_sim.fleet import Fleet
    shape = traci.lane.getShape(leftmost_lane_id)
    return Fleet(drive_mode=drive_mode, set_speed_mps=SET_SPEED_MPS, step_s=STEP_S, radar_period_s=RADAR_PERIOD_S,
                 sim_lane_width_m=traci.lane.getWidth(leftmost_lane_id), leftmost_lane_y_m=shape[0][1],
                 min_gap_m=MIN_GAP_M, paper_rule_tol_mps=PAPER_RULE_TOL_MPS, hard_brake_mps2=HARD_BRAKE_MPS2,
                 headway_min_speed_mps=HEADWAY_MIN_SPEED_MPS,
                 var_ids={"position": tc.VAR_POSITION, "speed": tc.VAR_SPEED, "acceleration": tc.VAR_ACCELERATION,
                          "road_id": tc.VAR_ROAD_ID, "leader": tc.VAR_LEADER, "follower": tc.VAR_FOLLOWER},
                 speed_of=traci.vehicle.getSpeed, visible_roads=visible_roads, sampled_roads=sampled_roads)


VARS_ALL = ("VAR_POSITION", "VAR_SPEED", "VAR_ACCELERATION", "VAR_ROAD_ID")


def subscribe_departed(traci, tc, fleet, vid, controlled, radar_seed):
    """A departed vehicle: its variable subscription (controlled: also SUMO's leader within the
    ACC's range and its follower) and its place in the fleet."""
    vars_all = [getattr(tc, v) for v in VARS_ALL]
    if controlled:
        traci.vehicle.subscribe(vid, vars_all + [tc.VAR_LEADER, tc.VAR_FOLLOWER],
                                parameters={tc.VAR_LEADER: lead_max_range_m(), tc.VAR_FOLLOWER: FOLLOWER_RANGE_M})
        traci.vehicle.setSpeedMode(vid, SPEED_MODE_BARRIER)
    else:
        traci.vehicle.subscribe(vid, vars_all)
    fleet.add(vid, traci.vehicle.getLength(vid), controlled, radar_seed)


def run(cfg: RunConfig, trace=None, progress=None):
    """progress(t_sim_s, cost, vehicles): called once per simulated minute (the benchmark's
    running figures); trace(vid, t_sim_s, x, v, state) per controlled vehicle-step."""
    setup()
    import libsumo as traci
    import numpy as np
    from libsumo import constants as tc

    if not (0.0 <= cfg.penetration <= 1.0):
        raise ValueError("penetration %r outside [0, 1]" % cfg.penetration)
    if cfg.style not in STYLES:
        raise ValueError("unknown style %r (sport, normal, eco)" % cfg.style)
    rds = C.load_rds(cfg.rds)
    gantries = C.load_westbound_gantries(cfg.gantries)
    sched = load_schedule(cfg.schedule)
    t0 = cfg.start_unix if cfg.start_unix is not None else rds.times_unix[0]
    dur = cfg.duration_s if cfg.duration_s is not None else rds.times_unix[-1] - t0
    net = Network(rds, gantries, cfg.mm_hi, cfg.mm_lo, t0, t0 + dur).write(cfg.work_dir, cfg.penetration)
    g_x = sorted((net.x(mm), g) for g, mm in net.gantries())
    g_xs = np.array([gx for gx, _ in g_x])
    limits = PostedLimits(sched, [g for _, g in g_x])
    traci.start([sumo_binary("sumo"), "-n", net.net_file, "-r", net.routes_file, "-a", net.add_file,
                 "--step-length", str(STEP_S), "--seed", str(cfg.seed), "--begin", "0",
                 "--end", str(dur + cfg.reference_steps * STEP_S),
                 "--collision.action", "remove", "--collision.check-junctions", "true",
                 "--collision.mingap-factor", "0", "--no-step-log", "true", "--no-warnings", "true",
                 "--time-to-teleport", "300", "--default.speeddev", "0"])
    m = Metrics()
    depart_t = {}
    controlled = set()
    end_edge = net.main_edges[-1]
    x_end = net.x(cfg.mm_lo)
    seg_m = 1000.0
    st_sorted = sorted((net.x(mm), mm) for mm in net.stations)
    station_acc = {}    # (mm, bin) -> [sum, n]
    cost = {"sumo_s": 0.0, "fetch_s": 0.0, "fleet_s": 0.0, "command_s": 0.0, "metrics_s": 0.0,
            "ctrl_vehicle_steps": 0, "steps": 0, "ctrl_steps": 0, "fetched_vehicle_steps": 0,
            "lf_s": 0.0, "lf_samples": 0, "lf_sampled_vehicle_steps": 0}
    sample_every = int(round(SAMPLE_PERIOD_S / STEP_S))
    accel_edges = {e for e, (_, _, lane0) in net.edge_x.items() if lane0 == 1}   # lane 0: acceleration lane
    merging = set()      # controlled vehicles where a lane ends on their route (SPEED_MODE_MERGE)
    dest = {}            # controlled vehicle -> the last edge of its route
    step = 0
    try:
        fleet = make_fleet(traci, tc, STYLES[cfg.style], "%s_%d" % (net.main_edges[0], C.LANES - 1))
        fleet.set_gantries(list(g_xs))
        while traci.simulation.getMinExpectedNumber() > 0 or step * STEP_S < dur:
            if step * STEP_S >= dur:
                break
            w0 = CLOCK()
            traci.simulationStep()
            w1 = CLOCK()
            cost["sumo_s"] += w1 - w0
            cost["steps"] += 1
            step += 1
            t_sim = traci.simulation.getTime()
            stamp = t0 + t_sim
            for vid in traci.simulation.getDepartedIDList():
                depart_t[vid] = t_sim
                ctl = traci.vehicle.getTypeID(vid).startswith("middleway")
                if ctl:
                    controlled.add(vid)
                    dest[vid] = traci.vehicle.getRoute(vid)[-1]
                subscribe_departed(traci, tc, fleet, vid, ctl, zlib.crc32(("%d/%s" % (cfg.seed, vid)).encode()))
            arrived = traci.simulation.getArrivedIDList()
            for vid in arrived:
                if vid in controlled:
                    controlled.discard(vid)
                    dest.pop(vid, None)
                    fleet.remove(vid)
                if vid in depart_t:
                    m.travel_times.append(t_sim - depart_t.pop(vid))
            m.collisions += len(traci.simulation.getCollisions())
            m.teleports += traci.simulation.getStartingTeleportNumber()
            m.arrived_end += sum(1 for vid in arrived if ("_" + end_edge + "_") in vid)
            sample = step % sample_every == 0
            if progress is not None and step % PROGRESS_EVERY == 0:
                progress(t_sim, cost, len(depart_t))
            if not controlled and not sample:
                continue
            # every vehicle's subscription (the controlled vehicles' radar needs it each step)
            f0 = CLOCK()
            state = traci.vehicle.getAllSubscriptionResults()
            lim = limits.at(stamp)
            f1 = CLOCK()
            # controlled vehicles: radar, lead, gantry, pipeline, metrics (C++), then the commands
            names, speeds, states, xs, vs = fleet.step(stamp, state, lim, trace is not None, sample)
            f2 = CLOCK()
            set_speed = traci.vehicle.setSpeed
            drivers = set(fleet.drivers)
            for vid, v in zip(names, speeds):
                set_speed(vid, -1.0 if vid in drivers else v)   # -1: SUMO's own driver model
            merging = _merge_modes(traci, fleet, state, names, accel_edges, net.exit_edge, dest, merging, tc, drivers)
            f3 = CLOCK()
            if controlled:
                cost["fetch_s"] += f1 - f0
                cost["fetched_vehicle_steps"] += len(state)
                cost["ctrl_steps"] += 1
                cost["ctrl_vehicle_steps"] += len(names)
            else:
                cost["metrics_s"] += f1 - f0
            cost["fleet_s"] += f2 - f1
            cost["command_s"] += f3 - f2
            if names and step % LF_SAMPLE_EVERY == 0:
                lead_range_m = lead_max_range_m()
                # SUMO computes the subscribed leader/follower inside its step: time the same
                # searches (the getters) now and then, to move their cost to the controlled side
                l0 = CLOCK()
                for vid in names:
                    traci.vehicle.getLeader(vid, lead_range_m)
                    traci.vehicle.getFollower(vid, FOLLOWER_RANGE_M)
                cost["lf_s"] += CLOCK() - l0
                cost["lf_samples"] += 1
                cost["lf_sampled_vehicle_steps"] += len(names)
            if trace is not None:
                for vid, st in zip(names, states):
                    s = state[vid]
                    trace(vid, t_sim, s[tc.VAR_POSITION][0], s[tc.VAR_SPEED], st)
            if sample:
                # all vehicles on the main line, sampled (vectorised)
                s0 = CLOCK()
                _sample(m, xs, vs, g_xs, lim, seg_m)
                if cfg.record_stations:
                    bin_i = int(t_sim // 30.0)
                    for sx, mm in st_sorted:
                        near = (xs - STATION_HALF_WIDTH_M <= sx) & (sx <= xs + STATION_HALF_WIDTH_M)
                        n = int(near.sum())
                        if n:
                            a = station_acc.setdefault((mm, bin_i), [0.0, 0])
                            a[0] += float(vs[near].sum())
                            a[1] += n
                cost["metrics_s"] += CLOCK() - s0
        m.ctrl = fleet.metrics
        if cfg.reference_steps > 0:
            cost["reference"] = _reference(traci, tc, controlled, cfg.reference_steps)
    finally:
        traci.close()
    row = _row(cfg, rds, m, dur, x_end)
    row["_cost"] = cost
    row["_human"] = net.human   # the human drivers' fitted IDM (corridor.fit_human_driver)
    if cfg.record_stations:
        row["_stations"] = {k: a[0] / a[1] for k, a in station_acc.items()}
        row["_t0"] = t0
    return row


def _merge_modes(traci, fleet, state, names, accel_edges, exit_edge, dest, merging, tc, drivers=()):
    """The speed mode of each controlled vehicle: SPEED_MODE_MERGE while on an acceleration lane
    (lateral position beyond the main lanes), on the main edge before its own off-ramp or taken
    over by its driver (drivers), SPEED_MODE_BARRIER elsewhere. Returns the new set."""
    now = set(drivers)
    for vid in names:
        s = state[vid]
        road = s[tc.VAR_ROAD_ID]
        if ((road in accel_edges and fleet.lane_of(s[tc.VAR_POSITION][1]) > C.LANES)
                or (road in exit_edge and dest.get(vid) == exit_edge[road])):
            now.add(vid)
    for vid in now - merging:
        traci.vehicle.setSpeedMode(vid, SPEED_MODE_MERGE)
    for vid in merging - now:
        if vid in state:
            traci.vehicle.setSpeedMode(vid, SPEED_MODE_BARRIER)
    return now


def _reference(traci, tc, controlled, steps, block=50):
    """After the measured run (its metrics are complete): SUMO's step with and without the
    vehicles' variable subscriptions, in alternating blocks of `block` steps, so the share of
    SUMO's step that is the subscriptions' bookkeeping (needed for the controlled vehicles'
    radar) is measured in the same run. The controlled vehicles drive as SUMO's drivers here."""
    for vid in controlled:
        traci.vehicle.setSpeed(vid, -1)
        traci.vehicle.setSpeedMode(vid, 31)
    vars_all = [getattr(tc, v) for v in VARS_ALL]
    out = {"with_s": 0.0, "with_steps": 0, "with_vehicle_steps": 0, "without_s": 0.0, "without_steps": 0,
           "without_vehicle_steps": 0}
    subscribed = True
    done = 0
    while done < steps and traci.simulation.getMinExpectedNumber() > 0:
        ids = traci.vehicle.getIDList()
        for vid in ids:
            if subscribed:
                traci.vehicle.subscribe(vid, vars_all)
            else:
                traci.vehicle.unsubscribe(vid)
        key = "with" if subscribed else "without"
        for _ in range(min(block, steps - done)):
            n = traci.vehicle.getIDCount()
            c0 = CLOCK()
            traci.simulationStep()
            out[key + "_s"] += CLOCK() - c0
            out[key + "_steps"] += 1
            out[key + "_vehicle_steps"] += n
            done += 1
        subscribed = not subscribed
    return out


def _sample(m, xs, vs, g_xs, lim_mps, seg_m):
    """One 1 Hz sample of the vehicles on main-line edges: speed sums, VSL compliance against
    the limit of the last gantry passed, speeds per 1 km segment."""
    import numpy as np
    if len(xs) == 0:
        return
    m.all_samples += len(xs)
    m.all_speed_sum += float(vs.sum())
    gi = np.searchsorted(g_xs, xs, side="right") - 1
    lim = np.where(gi >= 0, lim_mps[np.clip(gi, 0, None)], np.nan) if len(g_xs) else np.full(len(xs), np.nan)
    ok = np.isfinite(lim)
    m.all_limited += int(ok.sum())
    m.all_compliant += int((vs[ok] <= lim[ok] + PAPER_RULE_TOL_MPS).sum())
    seg = np.floor_divide(xs, seg_m).astype(np.int64)
    for k in np.unique(seg):
        v = vs[seg == k]
        a = m.seg.setdefault(int(k), [0, 0.0, 0.0])
        a[0] += len(v)
        a[1] += float(v.sum())
        a[2] += float((v * v).sum())


def _std(n, total, total_sq):
    """Sample standard deviation from the count, sum and sum of squares."""
    if n < 2:
        return float("nan")
    return math.sqrt(max(0.0, (total_sq - total * total / n) / (n - 1)))


def _row(cfg, rds, m, dur, x_end):
    c = m.ctrl
    ctrl_steps = c["ctrl_steps"]
    n = max(1, ctrl_steps)
    paper_n = max(1, c["paper_below"] + c["paper_at"] + c["paper_above"])
    segs = sorted(m.seg)
    seg_std = [_std(*m.seg[s]) for s in segs]
    half = len(seg_std) // 2
    up = [s for s in seg_std[:half] if math.isfinite(s)]
    down = [s for s in seg_std[half:] if math.isfinite(s)]
    total = [sum(m.seg[s][i] for s in segs) for i in range(3)]
    nan = float("nan")
    modes = c["mode_steps"]
    return {
        "day": rds.day, "penetration": cfg.penetration, "style": cfg.style, "seed": cfg.seed,
        "duration_s": dur, "controlled_vehicle_s": round(ctrl_steps * STEP_S, 3),
        "share_mode_normal": modes[1] / n if ctrl_steps else nan,
        "share_mode_vsl": modes[2] / n if ctrl_steps else nan,
        "share_mode_middleway": modes[3] / n if ctrl_steps else nan,
        "share_mode_cbf": modes[4] / n if ctrl_steps else nan,
        "share_paper_below": c["paper_below"] / paper_n if ctrl_steps else nan,
        "share_paper_at": c["paper_at"] / paper_n if ctrl_steps else nan,
        "share_paper_above": c["paper_above"] / paper_n if ctrl_steps else nan,
        "vsl_compliance_controlled": c["ctrl_compliant"] / paper_n if ctrl_steps else nan,
        "vsl_compliance_all": m.all_compliant / m.all_limited if m.all_limited else nan,
        "mean_speed_mps": m.all_speed_sum / max(1, m.all_samples),
        "mean_travel_time_s": sum(m.travel_times) / len(m.travel_times) if m.travel_times else nan,
        "out_per_hour": m.arrived_end / (dur / 3600.0),
        "min_gap_m": c["min_gap_m"] if math.isfinite(c["min_gap_m"]) else nan,
        "min_time_headway_s": c["min_headway_s"] if math.isfinite(c["min_headway_s"]) else nan,
        "collisions": m.collisions,
        "teleports": m.teleports,
        "fcw_events": c["fcw_events"],
        "driver_takeovers": c["driver_takeovers"],
        "driver_share": c["driver_steps"] / ctrl_steps if ctrl_steps else nan,
        "hard_brakes_behind_controlled": c["hard_brakes_behind"],
        "speed_std_mps": _std(*total),
        "speed_std_upstream_mps": sum(up) / len(up) if up else nan,
        "speed_std_downstream_mps": sum(down) / len(down) if down else nan,
        "error": "",
    }
