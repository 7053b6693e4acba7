"""One run: the corridor window in SUMO (0.1 s steps) with a share p of the inflow driven by
MiddlewayPipeline at 10 Hz. Returns the run's metrics (one table row).

The per-step work is C++ (middleway_sumo.sumo_fleet, core/sumo_fleet.h): libsumo's C++ API
steps SUMO, registers departures and arrivals, reads every vehicle's position, speed and road
with libsumo's getters and each controlled vehicle's SUMO leader and follower (and that
follower's acceleration), runs middleway_sim's fleet (each controlled vehicle's radar view by middleway_sim's
RadarModel, lead, posted limit, MiddlewayPipeline cycle, metrics) and sends the commands.
Python calls it twice per step (advance, control) and keeps the 1 Hz all-vehicle metrics."""
import bisect
import csv
import math
import time
import dataclasses
from dataclasses import dataclass

from . import corridor as C
from .env import setup, sumo_binary
from .network import CONTROLLED_VTYPE_ID, HUMAN_RAMP_VTYPE_ID, Network
from .radar import lead_max_range_m

STEP_S = 0.1
# SUMO tries every waiting vehicle of an edge each step, not only the first: by default a
# vehicle that must wait for a gap held back every vehicle behind it on the main line's first
# edge (head-of-line blocking), and the main-line inflow fell far short of the data (README,
# "Insertion").
SUMO_INSERTION_ARGS = ["--eager-insert", "true"]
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
# The cost timers: this process's CPU time, so the costs (and their ratio) do not count the
# time other processes on a shared machine hold the core.
# SUMO teleports a vehicle that has not moved for this long to a later edge of its route
# (SUMO's default, kept: without it a jam at p = 1 can lock for good); -1: never
TIME_TO_TELEPORT_S = 300.0


def valid_time_to_teleport(s):
    """SUMO reads any negative time-to-teleport as "never": only -1 means that here, so a typo
    such as -300 for 300 is refused instead of switching teleports off."""
    return s == -1 or (math.isfinite(s) and s > 0)
# The controlled car's driver steers it (the ACC does not): SUMO's LC2013 makes its lane
# changes, with SUMO's defaults. A design variant may set them, as "driver/<name>" items among
# the controller params: name -> (the controlled vType's attribute, lowest, highest).
# lcAssertive divides the gap LC2013 requires; its range here (ASSUMED) is a tenth to ten times
# SUMO's default 1 (the humans' RMSE choice is 3, network.Network).
DRIVER_PARAMS = {"driver/lc_assertive": ("lcAssertive", 0.1, 10.0)}
# ... or whether the driver lets in a neighbour that signals into the car's lane: name -> (the
# C++ run's argument, lowest, highest). yield_range_m (SumoFleetConfig): the nearest such
# neighbour ahead within this gap is the car's lead; 0, the default, never (the car's ACC
# ignores blinkers); at most the ACC's lead range, the farthest SUMO's leader is looked for.
DRIVER_RUN_PARAMS = {"driver/yield_range_m": ("yield_range_m", 0.0, lead_max_range_m)}
# a variant of the human drivers (corridor.HumanDriver field, range): the model's sensitivity
HUMAN_PARAMS = {"human/merged_lc_assertive": ("merged_lc_assertive", 0.1, 10.0)}


def split_variant(params):
    """A variant -> (the pipeline's params for the C++ run, the driver's vType attributes, the
    human drivers' HumanDriver fields, the driver's arguments of the C++ run)."""
    pipeline, vtype, human, run_args = {}, {}, {}, {}
    for name, value in (params or {}).items():
        if name in DRIVER_PARAMS:
            vtype[DRIVER_PARAMS[name][0]] = value
        elif name in DRIVER_RUN_PARAMS:
            run_args[DRIVER_RUN_PARAMS[name][0]] = value
        elif name in HUMAN_PARAMS:
            human[HUMAN_PARAMS[name][0]] = value
        else:
            pipeline[name] = value
    return pipeline, vtype, human, run_args


def variant_error(params):
    """"" when a run accepts this variant, else why not: driver/ and human/ items by the ranges of
    DRIVER_PARAMS, DRIVER_RUN_PARAMS and HUMAN_PARAMS, the rest by the C++ pipeline's own check
    (its parameters and ranges, as on the car)."""
    from middleway_sumo.sumo_fleet import check_controller_params
    for name, value in sorted((params or {}).items()):
        for prefix, known in (("driver/", dict(DRIVER_PARAMS, **DRIVER_RUN_PARAMS)), ("human/", HUMAN_PARAMS)):
            if not name.startswith(prefix):
                continue
            if name not in known:
                return "unknown parameter %s (%s: %s)" % (name, prefix[:-1], ", ".join(sorted(known)))
            _, lo, hi = known[name]
            hi = hi() if callable(hi) else hi
            if not (lo <= value <= hi):   # also false for NaN
                return "%s = %g outside [%g, %g]" % (name, value, lo, hi)
    return check_controller_params(split_variant(params)[0])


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
    # a design variant of the car's laws: {"<nodelet>/<parameter>": value} as in the controller's
    # config/middleway.yaml (e.g. "speed_controller/cbf_t_min_s"), or of its driver's lane changes
    # ("driver/lc_assertive", DRIVER_PARAMS), or a variant of the human drivers (HUMAN_PARAMS);
    # empty: the car's own numbers, SUMO's defaults and the README's human drivers
    controller_params: dict = dataclasses.field(default_factory=dict)
    time_to_teleport_s: float = TIME_TO_TELEPORT_S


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
        self.travel_time_sum_s = 0.0  # vehicles departed and arrived within the run
        self.travel_time_n = 0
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

        changes = sorted({t for ts in self.times for t in ts})
        self.changes = changes
        self.valid = (math.inf, -math.inf)   # the cached limits hold for valid[0] <= t < valid[1]
        self.cached = None

    def at(self, t_unix):
        lo, hi = self.valid
        if lo <= t_unix < hi:
            return self.cached
        out = self.np.full(len(self.rows), math.nan)
        for i, (ts, rows) in enumerate(zip(self.times, self.rows)):
            j = bisect.bisect_right(ts, t_unix) - 1   # the last change at or before t (posted_mph's rule)
            if j >= 0:
                out[i] = rows[j][1] * C.MPS_PER_MPH
        k = bisect.bisect_right(self.changes, t_unix)   # no gantry changes between these two
        self.valid = (self.changes[k - 1] if k > 0 else -math.inf, self.changes[k] if k < len(self.changes) else math.inf)
        self.cached = out
        return out


def open_run(sumo_args, leftmost_lane, drive_mode, seed, visible_roads="m:", sampled_roads="m", net=None,
             controller_params=None, driver_run_args=None):
    """The C++ run (middleway_sumo.sumo_fleet.Run): starts SUMO with sumo_args; the lane geometry
    (width, lateral position of the leftmost lane) is read from the network. The radar sees the
    vehicles on roads whose id starts with one of visible_roads (the main line "m..." and
    junctions ":...", not the ramps); the 1 Hz metrics sample sampled_roads. net (a corridor
    Network): its acceleration lanes, off-ramps and downstream end. controller_params: a design
    variant of the pipeline (RunConfig.controller_params); driver_run_args: of the driver
    (DRIVER_RUN_PARAMS' arguments, e.g. yield_range_m)."""
    from middleway_sumo.sumo_fleet import Run
    roads = {}
    if net is not None:
        roads = dict(acceleration_edges={e for e, (_, _, lane0) in net.edge_x.items() if lane0 == 1},
                     exit_of=dict(net.exit_edge), main_lanes=C.LANES, arrival_marker="_%s_" % net.main_edges[-1])
        if net.human.merged_lc_assertive != net.human.ramp_lc_assertive:
            roads.update(ramp_type_id=HUMAN_RAMP_VTYPE_ID, merged_lc_params={"lcAssertive": net.human.merged_lc_assertive})
        if net.head_edges and net.human.head_drop:
            roads.update(head_edges=list(net.head_edges), head_tau_s=list(net.human.head_tau_s),
                         head_interval_s=net.human.head_interval_s)
    return Run(sumo_args=sumo_args, leftmost_lane=leftmost_lane, drive_mode=drive_mode, set_speed_mps=SET_SPEED_MPS,
               step_s=STEP_S, radar_period_s=RADAR_PERIOD_S, min_gap_m=MIN_GAP_M,
               paper_rule_tol_mps=PAPER_RULE_TOL_MPS, hard_brake_mps2=HARD_BRAKE_MPS2,
               headway_min_speed_mps=HEADWAY_MIN_SPEED_MPS, visible_roads=visible_roads,
               sampled_roads=sampled_roads, lead_range_m=lead_max_range_m(), follower_range_m=FOLLOWER_RANGE_M,
               speed_mode_barrier=SPEED_MODE_BARRIER, speed_mode_merge=SPEED_MODE_MERGE, run_seed=seed,
               controlled_type_prefix=CONTROLLED_VTYPE_ID, controller_params=dict(controller_params or {}),
               **dict(roads, **(driver_run_args or {})))


def sumo_command(net, seed, duration_s, time_to_teleport_s):
    """The SUMO command line of a run on the written network net (a corridor Network)."""
    return [sumo_binary("sumo"), "-n", net.net_file, "-r", net.routes_file, "-a", net.add_file,
            "--step-length", str(STEP_S), "--seed", str(seed), "--begin", "0", "--end", str(duration_s),
            "--collision.action", "remove", "--collision.check-junctions", "true",
            "--collision.mingap-factor", "0", "--no-step-log", "true", "--no-warnings", "true",
            "--time-to-teleport", "%g" % time_to_teleport_s, "--default.speeddev", "0"] + SUMO_INSERTION_ARGS


def run(cfg: RunConfig, trace=None, progress=None, observer=None):
    """progress(t_sim_s, cost, vehicles): called once per simulated minute (the benchmark's
    running figures; cost: the C++ run's CPU time per part); trace(vid, t_sim_s, x, v, state)
    per controlled vehicle-step; observer(sumo_run, t_sim_s) after each SUMO step, before its
    control (the collision log)."""
    c_start = CLOCK()
    setup()
    import numpy as np

    if not (0.0 <= cfg.penetration <= 1.0):
        raise ValueError("penetration %r outside [0, 1]" % cfg.penetration)
    if cfg.style not in STYLES:
        raise ValueError("unknown style %r (sport, normal, eco)" % cfg.style)
    if not valid_time_to_teleport(cfg.time_to_teleport_s):
        raise ValueError("time_to_teleport_s %r: must be -1 (never) or finite and > 0 s" % cfg.time_to_teleport_s)
    why = variant_error(cfg.controller_params)
    if why:
        raise ValueError("controller_params: " + why)
    pipeline_params, driver_vtype, human_params, driver_run_args = split_variant(cfg.controller_params)
    rds = C.load_rds(cfg.rds)
    gantries = C.load_westbound_gantries(cfg.gantries)
    sched = load_schedule(cfg.schedule)
    t0 = cfg.start_unix if cfg.start_unix is not None else rds.times_unix[0]
    dur = cfg.duration_s if cfg.duration_s is not None else rds.times_unix[-1] - t0
    net = Network(rds, gantries, cfg.mm_hi, cfg.mm_lo, t0, t0 + dur, controlled_vtype=driver_vtype,
                  human_params=human_params).write(
        cfg.work_dir, cfg.penetration)
    g_x = sorted((net.x(mm), g) for g, mm in net.gantries())
    g_xs = np.array([gx for gx, _ in g_x])
    limits = PostedLimits(sched, [g for _, g in g_x])
    sumo_args = sumo_command(net, cfg.seed, dur, cfg.time_to_teleport_s)
    m = Metrics()
    x_end = net.x(cfg.mm_lo)
    seg_m = 1000.0
    st_sorted = sorted((net.x(mm), mm) for mm in net.stations)
    station_acc = {}    # (mm, bin) -> [sum, n]
    sample_every = int(round(SAMPLE_PERIOD_S / STEP_S))
    cost_py = {"metrics_s": 0.0, "setup_s": 0.0}
    step = 0
    sim = open_run(sumo_args, "%s_%d" % (net.main_edges[0], C.LANES - 1), STYLES[cfg.style], cfg.seed, net=net,
                   controller_params=pipeline_params, driver_run_args=driver_run_args)
    try:
        sim.set_gantries(list(g_xs))
        cost_py["setup_s"] = CLOCK() - c_start   # network, SUMO's start
        while step * STEP_S < dur:
            t_sim = sim.advance()
            step += 1
            if observer is not None:
                observer(sim, t_sim)
            stamp = t0 + t_sim
            sample = step % sample_every == 0
            if progress is not None and step % PROGRESS_EVERY == 0:
                progress(t_sim, dict(sim.cost, **cost_py), sim.counts)
            if not sim.any_controlled and not sample:
                continue
            lim = limits.at(stamp)
            # C++: every vehicle's state, the controlled vehicles' radar, lead, gantry, pipeline,
            # metrics and commands
            _, xs, vs, states = sim.control(stamp, lim, sample, trace is not None)
            if trace is not None:
                for vid, x, v, st in states:
                    trace(vid, t_sim, x, v, st)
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
                cost_py["metrics_s"] += CLOCK() - s0
        m.ctrl = sim.metrics
        counts = sim.counts
        cost = dict(sim.cost, **cost_py)
    finally:
        sim.close()
    m.collisions = counts["collisions"]
    m.teleports = counts["teleports"]
    m.arrived_end = counts["arrived_end"]
    m.travel_time_sum_s = counts["travel_time_sum_s"]
    m.travel_time_n = counts["travel_time_n"]
    row = _row(cfg, rds, m, dur, x_end)
    row["_cost"] = cost
    row["_human"] = net.human   # the human drivers' IDM (corridor.human_driver)
    row["_head"] = (net.queue_head, list(net.head_edges))
    if cfg.record_stations:
        row["_stations"] = {k: a[0] / a[1] for k, a in station_acc.items()}
        row["_t0"] = t0
    return row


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
        "mean_travel_time_s": m.travel_time_sum_s / m.travel_time_n if m.travel_time_n else nan,
        "out_per_hour": m.arrived_end / (dur / 3600.0),
        "min_gap_m": c["min_gap_m"] if math.isfinite(c["min_gap_m"]) else nan,
        "min_time_headway_s": c["min_headway_s"] if math.isfinite(c["min_headway_s"]) else nan,
        "collisions": m.collisions,
        "teleports": m.teleports,
        "fcw_events": c["fcw_events"],
        "driver_takeovers": c["driver_takeovers"],
        "driver_share": c["driver_steps"] / ctrl_steps if ctrl_steps else nan,
        "radar_lead_share": c["radar_lead_steps"] / ctrl_steps if ctrl_steps else nan,
        "hard_brakes_behind_controlled": c["hard_brakes_behind"],
        "speed_std_mps": _std(*total),
        "speed_std_upstream_mps": sum(up) / len(up) if up else nan,
        "speed_std_downstream_mps": sum(down) / len(down) if down else nan,
        "error": "",
    }
