"""rosrun vsl_viz rds_latency RDS.csv [--lane N] [--bag DRIVE.bag] [--latency 0,60,120,300]
--out DIR

How wrong is roadside-radar (RDS) speed along a vehicle's path, as a function of the data's
latency? Reproduces the analysis of the middleway paper on any RDS morning and lane.
Writes DIR/summary.json, DIR/estimates.csv and the PNG figures; exit 0 on success, 2 on bad
input (with the reason on stderr), 1 on an unexpected failure.
"""

import csv
import datetime
import hashlib
import json
import os
import sys

import numpy as np

from . import rds
from .cli_io import CliInputError, OneLineParser, OutputDir, check_out_dir, check_range
from .corridor_data import gps2vsl_data_path
from .rds import latency_label

# The paper's figures (one trajectory, I-24 westbound, 2023-08-29): std of the error, mph.
PAPER_STD_MPH = {0.0: 2.35, 60.0: 7.45, 120.0: 10.35, 300.0: 12.91}


def default_mm_locations():
    return gps2vsl_data_path("mm_locations.csv")


class Progress:
    """One updating line on a terminal; a line per message otherwise (logs stay readable)."""

    def __init__(self, stream=sys.stderr, quiet=False):
        self.stream, self.quiet = stream, quiet
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.open = False

    def __call__(self, text):
        if self.quiet:
            return
        if self.tty:
            self.stream.write("\r\033[K" + text)
            self.open = True
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def count(self, label, k, n):
        """k of n done: every step on a terminal, every 10 % in a log."""
        if self.tty or k == n or k % max(1, n // 10) == 0:
            self("%s: %d/%d" % (label, k, n))

    def done(self):
        if self.open:
            self.stream.write("\n")
            self.open = False


def build_parser():
    p = OneLineParser(
        prog="rds_latency",
        description="Error of roadside-radar (RDS) speed estimates along a trajectory, per "
                    "data latency (the middleway paper's analysis).")
    p.add_argument("rds_csv", help="RDS file: 30 s bins per station and lane, mph "
                                   "(layout of vsl_viz/data/rds/*.csv)")
    p.add_argument("--lane", type=int, default=1, help="lane 1-4 (default 1)")
    p.add_argument("--bag", help="drive bag: trajectory from /vsl/state (gps2vsl/VslState "
                                 "vehicle_mile_marker) or /gps/fix (sensor_msgs/NavSatFix); "
                                 "default: virtual westbound probes")
    p.add_argument("--latency", default="0,60,120,300",
                   help="latencies in seconds, comma separated; 0 = real time "
                        "(default 0,60,120,300)")
    p.add_argument("--out", required=True, help="output folder (created)")
    p.add_argument("--probe-every", type=float, default=120.0,
                   help="seconds between virtual probes (default 120)")
    p.add_argument("--from-mm", type=float, default=70.0, help="probe start MM (default 70)")
    p.add_argument("--to-mm", type=float, default=53.0,
                   help="probe end MM (default 53; the field ends at its westernmost station)")
    p.add_argument("--plot-probe", type=int, default=None,
                   help="index of the probe in the estimates plot (default: the probe with "
                        "the widest ideal speed range, i.e. through the worst congestion)")
    p.add_argument("--bag-time-offset", type=float, default=0.0,
                   help="seconds added to the bag's stamps to put the drive on the RDS "
                        "morning (a simulated drive on sim time)")
    p.add_argument("--vsl-topic", default="/vsl/state")
    p.add_argument("--gps-topic", default="/gps/fix")
    p.add_argument("--mm-locations", default=None,
                   help="I-24 mile-marker line for /gps/fix (default: gps2vsl's "
                        "data/mm_locations.csv)")
    p.add_argument("--no-plots", action="store_true", help="write JSON and CSV only")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    return p


def _sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _utc(t):
    return datetime.datetime.fromtimestamp(t, tz=datetime.timezone.utc).strftime(
        "%Y-%m-%dT%H:%M:%SZ")


def probes_trajectory(field, args, progress):
    starts = rds.probe_start_times(field, args.probe_every)
    if starts.size == 0:
        raise rds.RdsInputError("the RDS file is too short for one probe every %g s"
                                % args.probe_every)
    ts, xs, ids = [], [], []
    fallback_s, finished = 0.0, 0
    for k, t0 in enumerate(starts):
        t, x, fb, ok = rds.drive_probe(field, t0, args.from_mm, args.to_mm)
        ts.append(t)
        xs.append(x)
        ids.append(np.full(t.size, k))
        fallback_s += fb
        finished += ok
        progress.count("driving virtual probes", k + 1, starts.size)
    info = {"kind": "virtual westbound probes",
            "rule": "one every %g s from the first bin; each moves at the ideal estimate at "
                    "its point (where a point is unusable: mean of the usable ones of the 4, "
                    "none: its last speed, or it waits at its start), 1 s steps, from MM %g "
                    "to MM %g or the westernmost station"
                    % (args.probe_every, args.from_mm, args.to_mm),
            "probes": int(starts.size), "finished": int(finished),
            "unfinished_at_end_of_file": int(starts.size - finished),
            "fallback_speed_s": float(fallback_s),
            "to_mm_effective": float(max(args.to_mm, field.station_mm[0]))}
    return np.concatenate(ts), np.concatenate(xs), np.concatenate(ids), info


def choose_plot_probe(result, ids, requested):
    uniq = np.unique(ids)
    if requested is not None:
        if requested not in set(uniq.tolist()):
            raise rds.RdsInputError("--plot-probe %d: probes are numbered 0-%d"
                                    % (requested, uniq.max()))
        return requested
    best, best_range = int(uniq[0]), -1.0
    for k in uniq:
        v = result["ideal"][(ids == k) & result["common"]]
        if v.size > 60 and float(v.max() - v.min()) > best_range:
            best, best_range = int(k), float(v.max() - v.min())
    return best


def per_trajectory_std(result, ids, latencies, min_points=60):
    """Spread of the per-trajectory std over the trajectories (the paper's figure is the std
    along one trajectory): median and quartiles over trajectories with >= min_points scored."""
    per = {L: [] for L in latencies}
    for k in np.unique(ids):
        m = (ids == k) & result["common"]
        if m.sum() < min_points:
            continue
        for L in latencies:
            e = result["estimates"][L][m] - result["ideal"][m]
            if np.isfinite(e).all():
                per[L].append(float(np.std(e)))
    out = {}
    for L in latencies:
        v = np.array(per[L])
        out["%g" % L] = None if v.size == 0 else {
            "trajectories": int(v.size), "median_std_mph": float(np.median(v)),
            "p25_std_mph": float(np.percentile(v, 25)),
            "p75_std_mph": float(np.percentile(v, 75))}
    return out


def write_estimates_csv(path, result, ids, latencies):
    cols = ["trajectory", "t_s", "x_mm", "ideal_mph"] + \
        ["latency_%gs_mph" % L for L in latencies] + ["scored"]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(cols)
        for k in range(result["t_s"].size):
            row = [int(ids[k]), "%.1f" % result["t_s"][k], "%.4f" % result["x_mm"][k],
                   _fmt(result["ideal"][k])]
            row += [_fmt(result["estimates"][L][k]) for L in latencies]
            row.append(int(result["common"][k]))
            w.writerow(row)


def _fmt(v):
    return "" if not np.isfinite(v) else "%.3f" % v


def format_table(stats, latencies):
    lines = ["%-16s %8s %8s %9s %9s %8s  %s" % ("estimate", "std", "mean", "mean|e|", "p95|e|",
                                               "n", "paper std"),
             "%-16s %8s %8s %9s %9s %8s  %s" % ("", "mph", "mph", "mph", "mph", "", "mph")]
    for L in latencies:
        s = stats[L]
        paper = PAPER_STD_MPH.get(L)
        if s["n"] == 0:
            lines.append("%-16s %8s %8s %9s %9s %8d  %s" % (
                latency_label(L), "-", "-", "-", "-", 0,
                "%.2f" % paper if paper is not None else "-"))
            continue
        lines.append("%-16s %8.2f %8.2f %9.2f %9.2f %8d  %s" % (
            latency_label(L), s["std_mph"], s["mean_mph"], s["mean_abs_mph"],
            s["p95_abs_mph"], s["n"], "%.2f" % paper if paper is not None else "-"))
    return "\n".join(lines)


# Documented ranges of the numeric options (README_rds_latency.md).
PROBE_EVERY_RANGE_S = (10.0, 86400.0)  # shorter: millions of points for no new information
BAG_TIME_OFFSET_RANGE_S = (-4294967295.0, 4294967295.0)


def check_arguments(args):
    """Every numeric option finite and in its range, --out usable, before any work."""
    check_range("--probe-every", args.probe_every, *PROBE_EVERY_RANGE_S, unit="s")
    check_range("--from-mm", args.from_mm, *rds.MILE_MARKER_RANGE, unit="mile marker")
    check_range("--to-mm", args.to_mm, *rds.MILE_MARKER_RANGE, unit="mile marker")
    check_range("--bag-time-offset", args.bag_time_offset, *BAG_TIME_OFFSET_RANGE_S, unit="s")
    if args.plot_probe is not None and args.plot_probe < 0:
        raise rds.RdsInputError("--plot-probe %d: probes are numbered from 0" % args.plot_probe)
    check_out_dir(args.out)


def run(argv=None):
    args = build_parser().parse_args(argv)
    progress = Progress(quiet=args.quiet)
    latencies = rds.parse_latencies(args.latency)
    check_arguments(args)
    progress("reading %s (lane %d)" % (args.rds_csv, args.lane))
    field = rds.load_rds(args.rds_csv, args.lane)
    if args.bag:
        from . import rds_bag
        mm_line = None
        if not os.path.exists(args.bag):
            raise rds.RdsInputError("bag %s does not exist" % args.bag)
        mm_path = args.mm_locations or default_mm_locations()
        try:
            mm_line = rds_bag.load_mm_line(mm_path)
        except rds.RdsInputError:
            if args.mm_locations:
                raise  # asked for explicitly: a bad file is an error
        t, x, binfo = rds_bag.read_trajectory(args.bag, args.vsl_topic, args.gps_topic,
                                              mm_line, progress)
        t = t + args.bag_time_offset
        if t.size == 0:
            raise rds.RdsInputError("bag %s: no usable westbound trajectory point on %s "
                                    "(dropped: %s)" % (args.bag, binfo["topic"], binfo["dropped"]))
        inside = (t >= field.t0_s) & (t <= field.t_end_s)
        if not inside.any():
            raise rds.RdsInputError(
                "the bag's trajectory (%s to %s) does not overlap the RDS file (%s to %s); "
                "for a drive on simulated time pass --bag-time-offset %.0f to start it at the "
                "file's first bin" % (_utc(t[0]), _utc(t[-1]), _utc(field.t0_s),
                                      _utc(field.t_end_s),
                                      args.bag_time_offset + field.t0_s - t[0]))
        ids = np.zeros(t.size, dtype=int)
        binfo["kind"] = "drive bag"
        binfo["time_offset_s"] = args.bag_time_offset
        traj_info = binfo
    else:
        t, x, ids, traj_info = probes_trajectory(field, args, progress)
    progress("estimating %d trajectory points" % t.size)
    result = rds.analyse(field, t, x, latencies)
    progress.done()
    if result["points_scored"] == 0:
        raise rds.RdsInputError(
            "no trajectory point has the ideal and every latency's estimate (exclusions: %s); "
            "is the trajectory inside MM %.2f-%.2f and the file's time range?"
            % (result["excluded"], field.station_mm[0], field.station_mm[-1]))
    result["traj_ids"] = ids
    plot_id = choose_plot_probe(result, ids, args.plot_probe if not args.bag else None)

    per_traj = per_trajectory_std(result, ids, latencies)
    pm = ids == plot_id
    plot_stats = {"%g" % L: rds.error_stats(result["estimates"][L][pm & result["common"]]
                                            - result["ideal"][pm & result["common"]])
                  for L in latencies}
    quality = dict(field.quality)
    summary = {
        "tool": "vsl_viz rds_latency",
        "rds_file": args.rds_csv,
        "rds_sha256": _sha256(args.rds_csv),
        "lane": args.lane,
        "rds_time_range_utc": [_utc(field.t0_s), _utc(field.t_end_s)],
        "stations_mm": [float(field.station_mm[0]), float(field.station_mm[-1])],
        "estimators": {
            "ideal": "mean of the 4 RDS points around the trajectory point: the 2 stations "
                     "bracketing it at the 2 bins bracketing its time (bin time = bin end)",
            "latency_L": "mean of the 2 stations bracketing the point at the newest bin "
                         "reported at or before t - L (L = 0: real time)",
            "error": "estimate - ideal, over the points where the ideal and every latency "
                     "have an estimate (n); std_mph_own/n_own: over the points where this "
                     "latency alone has one"},
        "data_quality": quality,
        "trajectory": traj_info,
        "points": result["points"],
        "points_scored": result["points_scored"],
        "excluded_points": result["excluded"],
        "latencies_s": latencies,
        "errors": {("%g" % L): result["stats"][L] for L in latencies},
        "per_trajectory_std": per_traj,
        "paper_std_mph": {("%g" % L): v for L, v in PAPER_STD_MPH.items()},
        "plot_trajectory": int(plot_id),
        "plot_trajectory_errors": plot_stats,
    }
    with OutputDir(args.out) as tmp:  # every file, or none of them
        with open(os.path.join(tmp, "summary.json"), "w") as fh:
            json.dump(summary, fh, indent=2)
            fh.write("\n")
        write_estimates_csv(os.path.join(tmp, "estimates.csv"), result, ids, latencies)
        if not args.no_plots:
            from . import rds_plots
            name = os.path.basename(args.rds_csv)
            what = ("drive bag %s" % os.path.basename(args.bag)) if args.bag else \
                "virtual probe %d" % plot_id
            rds_plots.plot_trajectory(
                os.path.join(tmp, "trajectory.png"), result, pm,
                "RDS estimates along %s (%s, lane %d)" % (what, name, args.lane), latencies)
            rds_plots.plot_error_distributions(
                os.path.join(tmp, "error_distributions.png"), result,
                "Error vs ideal, %s lane %d" % (name, args.lane), latencies, PAPER_STD_MPH)
            rds_plots.plot_speed_field(
                os.path.join(tmp, "speed_field.png"), field, result, pm,
                "RDS speed field %s lane %d with the trajectories" % (name, args.lane))

    q = quality
    print("RDS %s lane %d: %d stations (MM %.2f-%.2f), %d bins of 30 s, %s to %s"
          % (args.rds_csv, args.lane, q["stations"], field.station_mm[0], field.station_mm[-1],
             q["bins"], _utc(field.t0_s), _utc(field.t_end_s)))
    print("bad data (unusable, not interpolated): %d of %d cells: blank %d, negative %d, "
          ">100 mph %d, absent bins %d (whole-corridor gap %d bins); station dropouts %d "
          "(%d not whole-corridor gaps); 0 mph kept %d"
          % (q["unusable_cells"], q["grid_cells"], q["blank_speed"], q["negative_speed"],
             q["over_100_mph"], q["absent_bins"], q["whole_corridor_gap_bins"],
             q["station_dropouts"], q["station_dropouts_excluding_whole_gaps"],
             q["zero_speed_kept"]))
    if args.bag:
        print("trajectory: %s on %s, %d points at 1 Hz" % (args.bag, traj_info["topic"],
                                                        traj_info["points_1hz"]))
    else:
        print("trajectory: %d virtual westbound probes (%d reached MM %.2f), %d points at 1 Hz"
              % (traj_info["probes"], traj_info["finished"], traj_info["to_mm_effective"],
                 result["points"]))
    print("scored %d points (excluded: %s)" % (result["points_scored"], result["excluded"]))
    print(format_table(result["stats"], latencies))
    if not args.bag:
        print("std along one probe (median [quartiles] over probes): " + ", ".join(
            "%s %.2f [%.2f-%.2f]" % (latency_label(L), p["median_std_mph"], p["p25_std_mph"],
                                     p["p75_std_mph"])
            for L, p in ((L, per_traj["%g" % L]) for L in latencies) if p))
    if not args.bag:
        print("std along the plotted probe %d: %s" % (plot_id, ", ".join(
            "%s %.2f" % (latency_label(L), plot_stats["%g" % L]["std_mph"])
            for L in latencies if plot_stats["%g" % L]["n"])))
    print("wrote %s" % os.path.join(args.out, "summary.json"))
    return 0


def main(argv=None):
    if argv is None:  # roslaunch appends __name:=, __log:=; they are not ours
        argv = [a for a in sys.argv[1:] if not (a.startswith("__") and ":=" in a)]
    try:
        return run(argv)
    except CliInputError as e:
        # on a terminal the progress line may be open: the error replaces it
        clear = "\r\033[K" if sys.stderr.isatty() else ""
        sys.stderr.write("%srds_latency: error: %s\n" % (clear, " ".join(str(e).split())))
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("\nrds_latency: interrupted\n")
        return 130
