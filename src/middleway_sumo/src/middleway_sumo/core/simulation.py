"""One run: the corridor window in SUMO (libsumo, in process, 0.1 s steps) with a share p of
the inflow driven by MiddlewayPipeline at 10 Hz. Returns the run's metrics (one table row)."""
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
from .radar import LEAD_MAX_RANGE_M, Radar

STEP_S = 0.1
RADAR_PERIOD_S = 0.05          # the TSS2 radar's 20 Hz: two cycles per 0.1 s step
SAMPLE_PERIOD_S = 1.0          # metrics sampling
STYLES = {"normal": 0, "sport": 1, "eco": 2}   # VehicleState.drive_mode values
SET_SPEED_MPS = 32.0           # ASSUMED driver set speed (the deployment's cap)
PAPER_RULE_TOL_MPS = 0.5       # paper's figure rule: |v - v_vsl| <= tol is "at" the limit
HARD_BRAKE_MPS2 = -3.0
STATION_HALF_WIDTH_M = 50.0    # simulated station speed: vehicles within +-50 m of the station
MIN_GAP_M = 2.5                # the controlled vType's minGap (network.Network._vtypes, middleway_d)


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


def posted_mph(sched, gantry, t_unix):
    rows = sched.get(gantry)
    if not rows or t_unix < rows[0][0]:
        return float("nan")
    val = rows[0][1]
    for t, mph in rows:
        if t > t_unix:
            break
        val = mph
    return val


class Metrics:
    def __init__(self):
        self.mode_steps = [0] * 5
        self.paper_steps = {"below": 0, "at": 0, "above": 0}
        self.ctrl_steps = 0
        self.ctrl_compliant = 0
        self.all_samples = 0
        self.all_compliant = 0
        self.all_limited = 0
        self.all_speed_sum = 0.0
        self.min_gap_m = math.inf
        self.min_headway_s = math.inf
        self.collisions = 0
        self.hard_brakes_behind = 0
        self.arrived_end = 0
        self.travel_times = []
        self.seg_speeds = {}     # (segment, sample) -> speeds
        self.teleports = 0
        self.fcw_events = 0      # rising edges of the controlled vehicles' forward-collision warning


def run(cfg: RunConfig, trace=None):
    setup()
    import libsumo as traci
    from libsumo import constants as tc
    from middleway_controller.pipeline import Config, DriveMode, Pipeline, RadarTrack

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
    g_x = [(net.x(mm), g) for g, mm in net.gantries()]
    g_x.sort()
    g_xs = [gx for gx, _ in g_x]
    g_ids = [g for _, g in g_x]
    traci.start([sumo_binary("sumo"), "-n", net.net_file, "-r", net.routes_file, "-a", net.add_file,
                 "--step-length", str(STEP_S), "--seed", str(cfg.seed), "--begin", "0", "--end", str(dur),
                 "--collision.action", "remove", "--collision.check-junctions", "true",
                 "--collision.mingap-factor", "0", "--no-step-log", "true", "--no-warnings", "true",
                 "--time-to-teleport", "300", "--default.speeddev", "0"])
    m = Metrics()
    pipelines, radars, depart_t = {}, {}, {}
    fcw_on = set()  # controlled vehicles whose forward-collision warning is on
    drive_mode = DriveMode(STYLES[cfg.style])
    length_of = {}
    end_edge = net.main_edges[-1]
    x_end = net.x(cfg.mm_lo)
    seg_m = 1000.0
    st_sorted = sorted((net.x(mm), mm) for mm in net.stations)
    st_xs = [sx for sx, _ in st_sorted]
    st_mm = [mm for _, mm in st_sorted]
    station_acc = {}    # (mm, bin) -> [sum, n]
    cost = {"sumo_s": 0.0, "ctrl_s": 0.0, "ctrl_vehicle_steps": 0, "steps": 0, "pipeline_s": 0.0}
    vars_all = [tc.VAR_POSITION, tc.VAR_SPEED, tc.VAR_ACCELERATION, tc.VAR_LENGTH, tc.VAR_ROAD_ID]
    step = 0
    try:
        while traci.simulation.getMinExpectedNumber() > 0 or step * STEP_S < dur:
            if step * STEP_S >= dur:
                break
            w0 = time.perf_counter()
            traci.simulationStep()
            w1 = time.perf_counter()
            cost["sumo_s"] += w1 - w0
            cost["steps"] += 1
            step += 1
            t_sim = traci.simulation.getTime()
            stamp = t0 + t_sim
            for vid in traci.simulation.getDepartedIDList():
                traci.vehicle.subscribe(vid, vars_all)
                depart_t[vid] = t_sim
                if traci.vehicle.getTypeID(vid).startswith("middleway"):
                    traci.vehicle.setSpeedMode(vid, 0)   # SUMO's safety checks off: the barrier keeps the gap
                    pipelines[vid] = Pipeline(Config())
                    radars[vid] = Radar(zlib.crc32(("%d/%s" % (cfg.seed, vid)).encode()), RadarTrack)
            for vid in traci.simulation.getArrivedIDList():
                if vid in depart_t:
                    pipelines.pop(vid, None)
                    radars.pop(vid, None)
                    fcw_on.discard(vid)
            m.collisions += len(traci.simulation.getCollisions())
            m.teleports += traci.simulation.getStartingTeleportNumber()
            arrived = traci.simulation.getArrivedIDList()
            state = traci.vehicle.getAllSubscriptionResults()
            for vid in arrived:
                if vid in depart_t:
                    dt = t_sim - depart_t.pop(vid)
                    m.travel_times.append(dt)
            m.arrived_end += sum(1 for vid in arrived if ("_" + end_edge + "_") in vid)
            # controlled vehicles: radar, lead, gantry, pipeline, command
            c0 = time.perf_counter()
            if pipelines:
                main = sorted((s[tc.VAR_POSITION][0], vid, s[tc.VAR_POSITION][1], s[tc.VAR_LENGTH], s[tc.VAR_SPEED])
                              for vid, s in state.items() if s[tc.VAR_ROAD_ID].startswith(("m", ":")))
                main_x = [o[0] for o in main]
                for vid, p in pipelines.items():
                    s = state.get(vid)
                    if s is None:
                        continue
                    x, y = s[tc.VAR_POSITION]
                    v = s[tc.VAR_SPEED]
                    gi = bisect.bisect_right(g_xs, x) - 1
                    gantry = g_ids[gi] if gi >= 0 else None
                    limit_mph = posted_mph(sched, gantry, stamp) if gantry is not None else float("nan")
                    vsl_ok = math.isfinite(limit_mph)
                    st, lead = drive_controlled(traci, tc, vid, p, radars[vid], state, main, main_x, stamp,
                                                limit_mph, drive_mode, cost)
                    cost["ctrl_vehicle_steps"] += 1
                    # per-step metrics of the controlled vehicles
                    m.ctrl_steps += 1
                    m.mode_steps[int(st.mode)] += 1
                    if st.fcw and vid not in fcw_on:
                        m.fcw_events += 1
                        fcw_on.add(vid)
                    elif not st.fcw:
                        fcw_on.discard(vid)
                    if vsl_ok:
                        vl = limit_mph * C.MPS_PER_MPH
                        if v < vl - PAPER_RULE_TOL_MPS:
                            m.paper_steps["below"] += 1
                        elif v <= vl + PAPER_RULE_TOL_MPS:
                            m.paper_steps["at"] += 1
                        else:
                            m.paper_steps["above"] += 1
                        if v <= vl + PAPER_RULE_TOL_MPS:
                            m.ctrl_compliant += 1
                    if lead and lead[0]:
                        gap = lead[1] + MIN_GAP_M  # bumper to bumper (getLeader leaves out minGap)
                        m.min_gap_m = min(m.min_gap_m, gap)
                        if v > 1.0:
                            m.min_headway_s = min(m.min_headway_s, gap / v)
                    if trace is not None:
                        trace(vid, t_sim, x, v, st)
                    # hard braking of the human directly behind
                    fol = traci.vehicle.getFollower(vid, 60.0)
                    if fol and fol[0] and fol[0] in state and fol[0] not in pipelines:
                        if state[fol[0]][tc.VAR_ACCELERATION] < HARD_BRAKE_MPS2:
                            m.hard_brakes_behind += 1
            cost["ctrl_s"] += time.perf_counter() - c0
            # all vehicles, sampled
            if step % int(round(SAMPLE_PERIOD_S / STEP_S)) == 0:
                k = int(t_sim // SAMPLE_PERIOD_S)
                bin_i = int(t_sim // 30.0)
                for vid, s in state.items():
                    x, y = s[tc.VAR_POSITION]
                    v = s[tc.VAR_SPEED]
                    if not s[tc.VAR_ROAD_ID].startswith("m"):  # ramps and junctions
                        continue
                    m.all_samples += 1
                    m.all_speed_sum += v
                    gi = bisect.bisect_right(g_xs, x) - 1
                    gantry = g_ids[gi] if gi >= 0 else None
                    lim = posted_mph(sched, gantry, stamp) if gantry is not None else float("nan")
                    if math.isfinite(lim):
                        m.all_limited += 1
                        if v <= lim * C.MPS_PER_MPH + PAPER_RULE_TOL_MPS:
                            m.all_compliant += 1
                    m.seg_speeds.setdefault(int(x // seg_m), []).append(v)
                    if cfg.record_stations:
                        j = bisect.bisect_left(st_xs, x - STATION_HALF_WIDTH_M)
                        while j < len(st_xs) and st_xs[j] <= x + STATION_HALF_WIDTH_M:
                            a = station_acc.setdefault((st_mm[j], bin_i), [0.0, 0])
                            a[0] += v
                            a[1] += 1
                            j += 1
    finally:
        traci.close()
    row = _row(cfg, rds, m, dur, x_end)
    row["_cost"] = cost
    row["_human"] = net.human   # the human drivers' fitted IDM (corridor.fit_human_driver)
    if cfg.record_stations:
        row["_stations"] = {k: a[0] / a[1] for k, a in station_acc.items()}
        row["_t0"] = t0
    return row


def drive_controlled(traci, tc, vid, p, radar, state, main, main_x, stamp, limit_mph, drive_mode, cost,
                     set_speed_mps=SET_SPEED_MPS):
    """One 10 Hz cycle of a controlled vehicle: what its car would publish (cruise engaged at
    the driver's set speed, the posted limit of its gantry, the ACC lead, two radar cycles at
    20 Hz), one MiddlewayPipeline cycle, and its command as the next step's speed (SUMO's
    checks are off for it: speed mode 0). main: (x, id, y, length, v) of the vehicles on the
    main line sorted by x, main_x their x. Returns (pipeline state, SUMO leader)."""
    s = state[vid]
    x, y = s[tc.VAR_POSITION]
    v = s[tc.VAR_SPEED]
    i0 = bisect.bisect_right(main_x, x)
    i1 = bisect.bisect_right(main_x, x + 160.0)
    others = [(o[1], o[0], o[2], o[3], o[4]) for o in main[i0:i1] if o[1] != vid]
    lead = traci.vehicle.getLeader(vid, LEAD_MAX_RANGE_M)
    p0 = time.perf_counter()
    p.add_cruise(stamp, True, set_speed_mps)
    vsl_ok = math.isfinite(limit_mph)
    p.add_vsl(stamp, vsl_ok, vsl_ok, limit_mph * C.MPS_PER_MPH if vsl_ok else float("nan"))
    if lead and lead[0]:
        gap = lead[1] + MIN_GAP_M  # getLeader's gap excludes the follower's minGap
        lv = state[lead[0]][tc.VAR_SPEED] if lead[0] in state else traci.vehicle.getSpeed(lead[0])
        p.add_lead(stamp, True, gap, lv - v)
    else:
        p.add_lead(stamp, False, 252.0, 0.0)
    p.add_radar_cycle(stamp - RADAR_PERIOD_S, radar.scan(x, y, v, others))
    p.add_radar_cycle(stamp, radar.scan(x, y, v, others))
    st = p.add_vehicle_state(stamp, v, drive_mode)
    cost["pipeline_s"] += time.perf_counter() - p0
    u = st.u_mps2 if (st is not None and st.command_published) else 0.0
    traci.vehicle.setSpeed(vid, max(0.0, v + u * STEP_S))
    return st, lead


def _std(xs):
    if len(xs) < 2:
        return float("nan")
    mu = sum(xs) / len(xs)
    return math.sqrt(sum((x - mu) ** 2 for x in xs) / (len(xs) - 1))


def _row(cfg, rds, m, dur, x_end):
    n = max(1, m.ctrl_steps)
    paper_n = max(1, sum(m.paper_steps.values()))
    segs = sorted(m.seg_speeds)
    seg_std = [_std(m.seg_speeds[s]) for s in segs]
    half = len(seg_std) // 2
    up = [s for s in seg_std[:half] if math.isfinite(s)]
    down = [s for s in seg_std[half:] if math.isfinite(s)]
    nan = float("nan")
    return {
        "day": rds.day, "penetration": cfg.penetration, "style": cfg.style, "seed": cfg.seed,
        "duration_s": dur, "controlled_vehicle_s": round(m.ctrl_steps * STEP_S, 3),
        "share_mode_normal": m.mode_steps[1] / n if m.ctrl_steps else nan,
        "share_mode_vsl": m.mode_steps[2] / n if m.ctrl_steps else nan,
        "share_mode_middleway": m.mode_steps[3] / n if m.ctrl_steps else nan,
        "share_mode_cbf": m.mode_steps[4] / n if m.ctrl_steps else nan,
        "share_paper_below": m.paper_steps["below"] / paper_n if m.ctrl_steps else nan,
        "share_paper_at": m.paper_steps["at"] / paper_n if m.ctrl_steps else nan,
        "share_paper_above": m.paper_steps["above"] / paper_n if m.ctrl_steps else nan,
        "vsl_compliance_controlled": m.ctrl_compliant / paper_n if m.ctrl_steps else nan,
        "vsl_compliance_all": m.all_compliant / m.all_limited if m.all_limited else nan,
        "mean_speed_mps": m.all_speed_sum / max(1, m.all_samples),
        "mean_travel_time_s": sum(m.travel_times) / len(m.travel_times) if m.travel_times else nan,
        "out_per_hour": m.arrived_end / (dur / 3600.0),
        "min_gap_m": m.min_gap_m if math.isfinite(m.min_gap_m) else nan,
        "min_time_headway_s": m.min_headway_s if math.isfinite(m.min_headway_s) else nan,
        "collisions": m.collisions,
        "teleports": m.teleports,
        "fcw_events": m.fcw_events,
        "hard_brakes_behind_controlled": m.hard_brakes_behind,
        "speed_std_mps": _std([v for s in segs for v in m.seg_speeds[s]]),
        "speed_std_upstream_mps": sum(up) / len(up) if up else nan,
        "speed_std_downstream_mps": sum(down) / len(down) if down else nan,
        "error": "",
    }
