"""The penetration sweep: one run per (day, p, style, seed), each a Ray task (or in process),
rows appended to DIR/results.csv as runs end; a rerun skips the rows already there."""
import csv
import datetime
import hashlib
import json
import math
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import traceback

from . import corridor as C
from .simulation import STYLES, RunConfig, run

KEY = ("day", "penetration", "style", "seed")
COLUMNS = ["day", "penetration", "style", "seed", "controller_params", "duration_s", "controlled_vehicle_s", "share_mode_normal",
           "share_mode_vsl", "share_mode_middleway", "share_mode_cbf", "share_paper_below", "share_paper_at",
           "share_paper_above", "vsl_compliance_controlled", "vsl_compliance_all", "mean_speed_mps",
           "mean_travel_time_s", "out_per_hour", "min_gap_m", "min_time_headway_s", "collisions", "teleports",
           "fcw_events", "driver_takeovers", "driver_share", "radar_lead_share", "hard_brakes_behind_controlled", "speed_std_mps", "speed_std_upstream_mps", "speed_std_downstream_mps",
           "error"]


def series(rows, metric):
    """One metric of a study's rows against p, per style: {style: (ps, means, below, above)}, the
    mean over seeds and the distances from it down to the lowest and up to the highest seed. A
    p = 0 run has no controlled vehicle, so its style does not matter: the p = 0 runs of every
    style (one or all three, as the sweep ran them) start every style's line. Failed runs and
    missing values are left out."""
    ok = [r for r in rows if not r.get("error") and r.get(metric, "") not in ("", "nan")]
    humans = [float(r[metric]) for r in ok if float(r["penetration"]) == 0.0]
    out = {}
    for style in sorted({r["style"] for r in ok}):
        pts = {0.0: list(humans)} if humans else {}
        for r in ok:
            p = float(r["penetration"])
            if r["style"] == style and p > 0.0:
                pts.setdefault(p, []).append(float(r[metric]))
        ps = sorted(pts)
        means = [sum(pts[p]) / len(pts[p]) for p in ps]
        out[style] = (ps, means, [max(0.0, m - min(pts[p])) for p, m in zip(ps, means)],
                      [max(0.0, max(pts[p]) - m) for p, m in zip(ps, means)])
    return out


def derive_schedule(tool, rds_path, gantries, out, t0_offset_s, duration_s):
    r = subprocess.run([tool, "--rds", rds_path, "--gantries", gantries, "--out", out,
                        "--start-offset", "%.1f" % t0_offset_s, "--duration", "%.1f" % duration_s],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise C.DataError("derive_vsl_schedule: " + r.stderr.strip().splitlines()[-1])
    return out


def variant_text(controller_params):
    """The table's text for a design variant: "name=value;..." sorted by name, "" for none."""
    return ";".join("%s=%.10g" % (k, v) for k, v in sorted((controller_params or {}).items()))


def parse_variant(items):
    """--controller-param NAME=VALUE items -> {name: value}; ValueError naming the bad item."""
    out = {}
    for it in items or []:
        name, eq, value = it.partition("=")
        try:
            v = float(value)
        except ValueError:
            v = None
        if not eq or not name.strip() or v is None:
            raise ValueError("--controller-param %r: expected NAME=NUMBER, e.g. speed_controller/cbf_t_min_s=1.0" % it)
        if name.strip() in out:
            raise ValueError("--controller-param %s given twice" % name.strip())
        out[name.strip()] = v
    return out


def check_variant(results_csv, controller_params):
    """A table holds one design variant: refuses to add runs of another to it (a resumed sweep
    would otherwise mix them under the same keys)."""
    if not os.path.exists(results_csv):
        return
    want = variant_text(controller_params)
    with open(results_csv, newline="") as f:
        have = {r.get("controller_params") or "" for r in csv.DictReader(f)}
    other = have - {want}
    if other:
        raise ValueError("%s holds runs with controller params %r, not %r: use another --out" % (
            results_csv, sorted(other)[0], want))


SETTINGS = "sweep.json"   # next to results.csv: what its runs are of, beyond the row's key


def sweep_settings(rds_path, t0_unix, duration_s, mm_hi, mm_lo, controller_params):
    """What every run of one table shares besides its key (day, p, style, seed): the RDS file
    (by content), the window and the span, the design variant."""
    with open(rds_path, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    return {"rds_sha256": digest, "start_unix": float(t0_unix), "duration_s": float(duration_s),
            "mm_hi": float(mm_hi), "mm_lo": float(mm_lo), "controller_params": variant_text(controller_params)}


def _setting_text(name, value):
    """A setting as the flag that gave it."""
    if name == "start_unix":
        return "--start %s" % datetime.datetime.utcfromtimestamp(value + C.CDT_OFFSET_S).strftime("%H:%M:%S")
    if name == "rds_sha256":
        return "an RDS file of sha256 %s" % value[:12]
    if name == "controller_params":
        return "--controller-param %r" % value
    return "--%s %g" % ({"duration_s": "duration", "mm_hi": "mm-hi", "mm_lo": "mm-lo"}[name], value)


def check_settings(out_dir, settings):
    """A table holds one sweep: refuses to resume into DIR when its runs were of another RDS
    file, window, span or variant (the key alone would take them as done, and the table would
    mix them); otherwise records the settings (a table without them, written before they were
    kept, takes this command's)."""
    path = os.path.join(out_dir, SETTINGS)
    if os.path.exists(path) and os.path.exists(os.path.join(out_dir, "results.csv")):
        try:
            with open(path) as f:
                have = json.load(f)
        except (OSError, ValueError) as e:
            raise ValueError("%s: unreadable (%s): use another --out" % (path, e))
        if not isinstance(have, dict):
            raise ValueError("%s: not a sweep's settings: use another --out" % path)
        diff = [k for k in settings if have.get(k) != settings[k]]
        if diff:
            raise ValueError("--out %s holds runs of %s (this command: %s): use another --out" % (
                out_dir, ", ".join(_setting_text(k, have[k]) if k in have else k + " unknown" for k in diff),
                ", ".join(_setting_text(k, settings[k]) for k in diff)))
        return
    os.makedirs(out_dir, exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(settings, f, indent=1, sort_keys=True)
    os.replace(tmp, path)


def run_task(spec, report=None):
    """One run; never raises: a failure is a row with its error. report(key, share): called once
    per simulated minute with the share of the run's window simulated so far."""
    row = {"day": spec["day"], "penetration": spec["penetration"], "style": spec["style"], "seed": spec["seed"],
           "controller_params": variant_text(spec.get("controller_params"))}
    try:
        with tempfile.TemporaryDirectory(prefix="mw_sumo_") as work:
            if spec.get("fail"):
                raise RuntimeError(spec["fail"])
            cfg = RunConfig(rds=spec["rds"], gantries=spec["gantries"], schedule=spec["schedule"],
                            penetration=spec["penetration"], style=spec["style"], seed=spec["seed"], work_dir=work,
                            start_unix=spec["start_unix"], duration_s=spec["duration_s"],
                            mm_hi=spec["mm_hi"], mm_lo=spec["mm_lo"],
                            controller_params=dict(spec.get("controller_params") or {}))
            key = key_of(spec)
            show = (lambda t_sim_s, _cost, _counts: report(key, t_sim_s / spec["duration_s"])) if report else None
            out = run(cfg, progress=show)
            out.pop("_cost", None)
            row.update(out)
    except Exception as e:  # recorded, the sweep goes on
        row["error"] = ("%s: %s" % (type(e).__name__, e)).replace("\n", " ")[:500]
        traceback.print_exc(file=sys.stderr)
    return row


def key_of(row):
    return (row["day"], "%.6g" % float(row["penetration"]), row["style"], str(int(float(row["seed"]))))


def load_done(path):
    if not os.path.exists(path):
        return {}
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key_of(r): r for r in rows if not r.get("error")}


def append_row(path, row):
    new = not os.path.exists(path)
    fields = COLUMNS
    if not new:
        # Resuming a table written by an older version: keep its columns (appending under
        # another header would shift every value of the rows already there).
        with open(path, newline="") as f:
            fields = next(csv.reader(f), None) or COLUMNS
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        if new:
            w.writeheader()
        w.writerow({k: ("%.10g" % v if isinstance(v, float) else v) for k, v in row.items() if k in fields})
        f.flush()
        os.fsync(f.fileno())


def progress(done, running, left, failed, shares=()):
    """The sweep's progress line: runs done, running (with the share of each one's window
    simulated so far, once it has reported: a run of hours shows it is moving) and left."""
    n = done + running + left
    width = 30
    filled = int(width * done / max(1, n))
    within = " (%s)" % ", ".join("%.0f %%" % (100.0 * x) for x in sorted(shares, reverse=True)) if shares else ""
    sys.stderr.write("\r[%s%s] %d done (%d failed), %d running%s, %d left " % (
        "#" * filled, "." * (width - filled), done, failed, running, within, left))
    sys.stderr.flush()


class ProgressBoard:
    """On Ray, the actor that the runs report how far they got to (run_task's report) and the
    driver reads, so that a run on another machine of a cluster reports too (serially, the
    run writes the line itself)."""

    def __init__(self):
        self.shares = {}

    def report(self, key, share):
        self.shares[key] = share

    def running(self):
        return dict(self.shares)


def run_progress(prog, duration_s):
    """progress for simulation.run in the one-run tools (collisions, station_fit): one stderr
    line, rewritten each simulated minute; the caller ends it with a newline."""
    wall0 = time.perf_counter()

    def show(t_sim_s, _cost, counts):
        sys.stderr.write("\r%s: %.0f of %.0f s simulated (%.0f %%), %.0f s wall, %d collisions so far " % (
            prog, t_sim_s, duration_s, 100.0 * t_sim_s / duration_s, time.perf_counter() - wall0,
            counts["collisions"]))
        sys.stderr.flush()
    return show


def check_ray_address(addr):
    if addr == "auto":
        return
    host, _, port = addr.rpartition(":")
    if not host or not port.isdigit():
        raise ValueError("--ray-address %r: expected HOST:PORT" % addr)
    try:
        socket.create_connection((host, int(port)), timeout=3.0).close()
    except OSError as e:
        raise ConnectionError("Ray address %s unreachable: %s" % (addr, e))


class Interrupted(BaseException):
    """The sweep was stopped by SIGINT or SIGTERM; the rows of the runs that ended are kept. A
    BaseException, as KeyboardInterrupt is, so that a run's own error handling does not record
    it as the run's failure."""

    def __init__(self, signum):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _interrupt(signum, _frame):
    raise Interrupted(signum)


def sweep(specs, results_csv, workers=0, ray_address=None):
    """Runs the specs not yet in results_csv. workers=0: serially in this process. SIGINT and
    SIGTERM stop it with Interrupted (the runs under way are dropped, to be run again by a
    rerun), on Ray too, whose own handlers end the process with a stack dump. A signal ignored
    when this started (SIGINT of a background job) stays ignored."""
    caught = [sig for sig in (signal.SIGINT, signal.SIGTERM) if signal.getsignal(sig) is not signal.SIG_IGN]
    before = {sig: signal.signal(sig, _interrupt) for sig in caught}
    try:
        return _sweep(specs, results_csv, workers, ray_address, caught)
    finally:
        for sig, h in before.items():
            signal.signal(sig, h if h is not None else signal.SIG_DFL)  # None: a handler set outside Python


def _sweep(specs, results_csv, workers, ray_address, caught):
    done = load_done(results_csv)
    todo = [s for s in specs if key_of(s) not in done]
    skipped = len(specs) - len(todo)
    if skipped:
        sys.stderr.write("%d runs already in %s: skipped\n" % (skipped, results_csv))
    failed = 0
    finished = 0
    if workers == 0 and ray_address is None:
        for i, s in enumerate(todo):
            progress(finished, 1, len(todo) - finished - 1, failed)
            row = run_task(s, report=lambda _key, share: progress(finished, 1, len(todo) - finished - 1, failed,
                                                                 [share]))
            failed += bool(row.get("error"))
            append_row(results_csv, row)
            finished += 1
        progress(finished, 0, 0, failed)
        sys.stderr.write("\n")
        return failed
    # Ray nices its workers (15) by default; the runs are the work here, at normal priority.
    os.environ.setdefault("RAY_worker_niceness", "0")
    import ray
    if ray_address:
        ray.init(address=ray_address, include_dashboard=False, log_to_driver=False)
    else:
        ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False,
                 runtime_env={"env_vars": {"PYTHONPATH": os.environ.get("PYTHONPATH", "")}})
    # Over Ray's handlers. Ray's wait runs in native code, which cannot take an exception from a
    # handler: the signal is noted and the loop stops after the wait.
    stop = []
    for sig in caught:
        signal.signal(sig, lambda signum, _frame: stop.append(signum))
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(run_task)
        board = ray.remote(num_cpus=0)(ProgressBoard).remote()
        report = lambda key, share: board.report.remote(key, share)  # noqa: E731 (pickled to the workers)
        pending = {remote.remote(s, report): s for s in todo}
        ended = set()
        reported = {}
        while pending:
            running = min(len(pending), int(ray.available_resources().get("CPU", 0)) or len(pending))
            progress(finished, min(len(pending), workers or running), len(pending) - min(len(pending), workers or running),
                     failed, [x for k, x in reported.items() if k not in ended])
            ready, _ = ray.wait(list(pending), num_returns=1, timeout=1.0)
            try:
                reported = ray.get(board.running.remote(), timeout=5.0)
            except ray.exceptions.GetTimeoutError:
                pass   # the line keeps the shares it had
            for ref in ready:
                s = pending.pop(ref)
                ended.add(key_of(s))
                try:
                    row = ray.get(ref)
                except Exception as e:  # the worker died
                    row = dict((k, s[k]) for k in KEY)
                    row["controller_params"] = variant_text(s.get("controller_params"))
                    row["error"] = ("%s: %s" % (type(e).__name__, e)).replace("\n", " ")[:500]
                failed += bool(row.get("error"))
                append_row(results_csv, row)
                finished += 1
            if stop:
                raise Interrupted(stop[0])
        progress(finished, 0, 0, failed)
        sys.stderr.write("\n")
    finally:
        ray.shutdown()
    return failed
