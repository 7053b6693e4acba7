"""Post-drive review of a middleway bag: the share of engaged time in each mode by two rules,
the forward-collision warnings and hold-back time, and plots of the speeds and of v_pr - v_vsl.

    rosrun vsl_viz report BAG --out DIR

Two mode rules (vsl_viz/palette.py):
- the controller's own mode (MiddlewayState.mode: CBF when the barrier binds, u_safe < u_nom);
- the paper's rule, which its mode shares and figures use: the ego speed against the posted
  limit, below it CBF-Mode, matching it (within PAPER_RULE_TOLERANCE_MPS) VSL-Mode, above it
  Middleway-Mode; engaged time without a valid limit has no paper mode and is counted apart.

Needs /middleway/state (middleway_controller/MiddlewayState) in the bag; time is taken from the
message stamps. Bags recorded before the warning fields existed report them as absent.
Writes DIR/summary.txt, DIR/mode_shares.csv, DIR/paper_rule_shares.csv, DIR/warnings.csv,
DIR/mode_shares.png, DIR/speed.png, DIR/vpr_minus_vsl.png; all of them or none.
"""
import csv
import math
import os
import sys
import time

from .cli_io import CliInputError, OneLineParser, OutputDir, check_out_dir, check_range

from gps2vsl.msg import VslState

from .palette import (ENGAGED_MODES, FCW_RGB, HOLD_BACK_RGB, MODE_COLORS, MODE_NAMES,
                      PAPER_COLORS, PAPER_MODES, PAPER_RULE_TOLERANCE_MPS, hex_color, mode_name,
                      paper_mode)

MPH_PER_MPS = 1.0 / VslState.MPS_PER_MPH
STATE_TOPIC = "/middleway/state"
STATE_TYPE = "middleway_controller/MiddlewayState"


class ReportError(CliInputError):
    """A problem with the input the user must fix; printed as one line, exit 2."""


class Progress:
    """One progress line on stderr: redrawn in place on a terminal, every 10 % otherwise."""

    def __init__(self, what, total, stream=sys.stderr):
        self.what, self.total, self.stream = what, max(total, 1), stream
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self.last_wall, self.last_decile, self.last_done = 0.0, -1, -1

    def update(self, done, final=False):
        if done == self.last_done:
            return
        self.last_done = done
        pct = 100.0 * done / self.total
        if self.tty:
            now = time.monotonic()
            if not final and done < self.total and now - self.last_wall < 0.2:
                return
            self.last_wall = now
            self.stream.write(f"\r{self.what}: {pct:5.1f}% ({done}/{self.total} messages)")
            if done >= self.total:
                self.stream.write("\n")
        else:
            decile = int(pct // 10)
            if decile == self.last_decile and not final:
                return
            self.last_decile = decile
            self.stream.write(f"{self.what}: {pct:5.1f}% ({done}/{self.total} messages)\n")
        self.stream.flush()


def read_states(bag_path, topic=STATE_TOPIC, progress_stream=sys.stderr):
    """The controller states of the bag as a list of dicts, in stamp order."""
    import rosbag  # Debian's python3-rosbag (/usr/bin/python3)

    if not os.path.isfile(bag_path):
        raise ReportError(f"{bag_path}: no such file")
    try:
        bag = rosbag.Bag(bag_path)
    except Exception as e:  # rosbag raises ROSBagException, ROSBagFormatException, ValueError...
        raise ReportError(f"{bag_path}: cannot read the bag: {e}") from e
    with bag:
        info = bag.get_type_and_topic_info().topics
        if topic not in info:
            have = ", ".join(f"{t} ({i.msg_type})" for t, i in sorted(info.items())) or "none"
            raise ReportError(f"{bag_path}: no {topic} ({STATE_TYPE}) in the bag, which the report needs. "
                              f"Topics in the bag: {have}")
        if info[topic].msg_type != STATE_TYPE:
            raise ReportError(f"{bag_path}: {topic} is {info[topic].msg_type}, expected {STATE_TYPE}")
        total = info[topic].message_count
        progress = Progress(f"reading {topic}", total, progress_stream)
        states = []
        n = 0
        try:
            for n, (_, msg, bag_t) in enumerate(bag.read_messages(topics=[topic]), 1):
                stamp = msg.header.stamp.to_sec()
                states.append({
                    "t_s": stamp if stamp > 0.0 else bag_t.to_sec(),
                    "mode": int(msg.mode), "engaged": bool(msg.engaged),
                    "v_ego": msg.v_ego_mps, "v_pr": msg.v_pr_mps if msg.v_pr_valid else math.nan,
                    "v_vsl": msg.v_vsl_mps if msg.vsl_valid else math.nan, "v_des": msg.v_des_mps,
                    "v_offset": msg.v_offset_mps,
                    # issue-12 fields; absent in bags recorded before them
                    "fcw": bool(getattr(msg, "fcw", False)), "fcw_reason": getattr(msg, "fcw_reason", ""),
                    "hold_back": bool(getattr(msg, "hold_back", False)),
                    "hold_back_reason": getattr(msg, "hold_back_reason", ""),
                    "warning_fields": hasattr(msg, "fcw"),  # the bag's own definition has them
                })
                progress.update(n)
        except Exception as e:  # rosbag: ROSBagException, OSError (bz2/lz4 chunk), struct.error...
            raise ReportError(f"{bag_path}: the bag is damaged: reading {topic} failed after {n} of "
                              f"{total} messages ({type(e).__name__}: {e})") from e
        progress.update(total, final=True)
    if not states:
        raise ReportError(f"{bag_path}: {topic} has no messages")
    states.sort(key=lambda s: s["t_s"])
    return states


def cycle_durations(states, max_gap_s=0.5):
    """How long each state holds (until the next one; the last one for the median step), None
    for a state followed by a gap longer than max_gap_s (no data there: not counted)."""
    dts = [b["t_s"] - a["t_s"] for a, b in zip(states, states[1:])]
    typical = sorted(dts)[len(dts) // 2] if dts else 0.0
    return [None if dt > max_gap_s else dt for dt in dts + [typical]]


def mode_durations(states, max_gap_s=0.5):
    """Seconds in each controller mode (engaged cycles only for modes 1-4), the drive's total,
    the engaged total and the time in gaps longer than max_gap_s (not counted)."""
    per_mode = {m: 0.0 for m in MODE_NAMES}
    total = engaged = gaps = 0.0
    for s, dt, full_dt in zip(states, cycle_durations(states, max_gap_s),
                              cycle_durations(states, math.inf)):
        if dt is None:
            gaps += full_dt
            continue
        total += dt
        mode = s["mode"] if s["engaged"] else 0
        per_mode[mode] = per_mode.get(mode, 0.0) + dt
        if mode != 0:
            engaged += dt
    return per_mode, total, engaged, gaps


def paper_rule_durations(states, max_gap_s=0.5, tol_mps=PAPER_RULE_TOLERANCE_MPS):
    """Engaged seconds in each mode of the paper's rule (ego speed against the posted limit),
    and engaged seconds without a valid limit (no paper mode)."""
    per = {m: 0.0 for m in PAPER_MODES}
    no_limit = 0.0
    for s, dt in zip(states, cycle_durations(states, max_gap_s)):
        if dt is None or not s["engaged"]:
            continue
        m = paper_mode(s["v_ego"], s["v_vsl"], tol_mps)
        if m is None:
            no_limit += dt
        else:
            per[m] += dt
    return per, no_limit


def warning_episodes(states, key, max_gap_s=0.5):
    """Runs of states with states[key] set: [(start_s, end_s, seconds, first reason)]."""
    runs = []
    open_run = None
    for s, dt in zip(states, cycle_durations(states, max_gap_s)):
        if s[key]:
            if open_run is None:
                open_run = [s["t_s"], s["t_s"], 0.0, s[key + "_reason"] or "(no reason given)"]
            open_run[1] = s["t_s"] + (dt or 0.0)
            open_run[2] += dt or 0.0
        elif open_run is not None:
            runs.append(tuple(open_run))
            open_run = None
    if open_run is not None:
        runs.append(tuple(open_run))
    return runs


def runs_of(states, key_of):
    """Contiguous [start_s, end_s, key] runs of key_of(state)."""
    runs = []
    for s, nxt in zip(states, states[1:] + [None]):
        key = key_of(s)
        end = nxt["t_s"] if nxt else s["t_s"]
        if runs and runs[-1][2] == key:
            runs[-1][1] = end
        else:
            runs.append([s["t_s"], end, key])
    return runs


def mode_runs(states):
    """Contiguous (start_s, end_s, mode) runs of the controller's mode, 0 when not engaged."""
    return runs_of(states, lambda s: s["mode"] if s["engaged"] else 0)


def paper_runs(states, tol_mps=PAPER_RULE_TOLERANCE_MPS):
    """Contiguous runs of the paper's mode (None: disengaged or no valid limit)."""
    return runs_of(states, lambda s: paper_mode(s["v_ego"], s["v_vsl"], tol_mps) if s["engaged"] else None)


def plot_speed(states, path, title):
    """Speeds over the controller's mode (shading), with a strip below in the paper's rule and
    the warnings (forward-collision warning red, hold-back amber)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    t0 = states[0]["t_s"]
    span_s = states[-1]["t_s"] - t0
    scale, unit = (60.0, "min") if span_s > 600 else (1.0, "s")
    t = [(s["t_s"] - t0) / scale for s in states]
    fig, (ax, strip) = plt.subplots(2, 1, figsize=(11, 6.0), dpi=110, sharex=True,
                                    gridspec_kw={"height_ratios": [5, 1]})
    used = set()
    for start, end, mode in mode_runs(states):
        ax.axvspan((start - t0) / scale, (end - t0) / scale, color=MODE_COLORS.get(mode, "#ffffff"),
                   alpha=0.22, lw=0)
        used.add(mode)
    ax.plot(t, [s["v_vsl"] for s in states], color="#222222", lw=2.0, ls="--", label="v_vsl (posted limit)")
    ax.plot(t, [s["v_pr"] for s in states], color="#e68a00", lw=1.4, label="v_pr (prevailing)")
    ax.plot(t, [s["v_des"] for s in states], color="#1f4fd1", lw=2.0, label="v_des (setpoint)")
    ax.plot(t, [s["v_ego"] for s in states], color="black", lw=1.4, label="v (ego)")
    ax.set_ylabel("speed [m/s]")
    ax.set_xlim(t[0], t[-1])
    ax.grid(alpha=0.3)
    mph = ax.secondary_yaxis("right", functions=(lambda v: v * MPH_PER_MPS, lambda v: v / MPH_PER_MPS))
    mph.set_ylabel("speed [mph]")
    lines = ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    ax.add_artist(lines)
    ax.legend(handles=[Patch(color=MODE_COLORS[m], alpha=0.35, label=mode_name(m)) for m in sorted(used)],
              loc="lower right", fontsize=8, title="controller mode", title_fontsize=8, framealpha=0.9)
    ax.set_title(title, fontsize=10)

    # The strip: the paper's rule on the upper half, the warnings on the lower half.
    paper_used = set()
    for start, end, m in paper_runs(states):
        if m is not None:
            strip.axvspan((start - t0) / scale, (end - t0) / scale, ymin=0.5, ymax=1.0,
                          color=PAPER_COLORS[m], lw=0)
            paper_used.add(m)
    handles = [Patch(color=PAPER_COLORS[m], label=m) for m in PAPER_MODES if m in paper_used]
    for key, rgb, label in (("hold_back", HOLD_BACK_RGB, "hold back (stale lead)"),
                            ("fcw", FCW_RGB, "forward-collision warning")):
        eps = warning_episodes(states, key, math.inf)
        for start, end, _, _ in eps:
            # at least one pixel wide: a warning of one cycle must still show
            width = max((end - start) / scale, (t[-1] - t[0]) / 1000.0)
            strip.axvspan((start - t0) / scale, (start - t0) / scale + width, ymin=0.0, ymax=0.5,
                          color=hex_color(rgb), lw=0)
        if eps:
            handles.append(Patch(color=hex_color(rgb), label=label))
    if not all(s["warning_fields"] for s in states):
        strip.text(0.5, 0.25, "forward-collision warning and hold-back: not recorded in this bag",
                   transform=strip.transAxes, ha="center", va="center", fontsize=8, color="#555555")
    strip.set_yticks([0.25, 0.75])
    strip.set_yticklabels(["warnings", "paper rule"], fontsize=8)
    strip.set_ylim(0, 1)
    strip.set_xlabel(f"time since start [{unit}]")
    if handles:
        strip.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.06, 1.0), fontsize=7,
                     framealpha=0.9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_vpr_minus_vsl(states, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    diffs = [s["v_pr"] - s["v_vsl"] for s in states
             if s["v_pr"] == s["v_pr"] and s["v_vsl"] == s["v_vsl"] and s["v_pr"] > 0.0]
    offsets = sorted({s["v_offset"] for s in states if s["v_offset"] > 0})
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=110)
    if diffs:
        lo, hi = math.floor(min(diffs)), math.ceil(max(diffs))
        bins = max(10, min(60, int((hi - lo) / 0.25)))
        ax.hist(diffs, bins=bins, range=(lo, hi if hi > lo else lo + 1), color="#4a7", edgecolor="white")
        ax.axvline(0.0, color="red", lw=1.5, label="v_pr = v_vsl")
        for off in offsets:
            ax.axvline(off, color="gold", lw=1.5, ls="--", label=f"v_offset {off:g} m/s (Middleway above)")
        ax.legend(fontsize=8)
        mean = sum(diffs) / len(diffs)
        ax.set_title(f"{title}\n{len(diffs)} cycles with v_pr and a valid VSL, mean {mean:+.2f} m/s", fontsize=10)
    else:
        ax.text(0.5, 0.5, "no cycle with both a valid v_pr and a valid VSL", ha="center", va="center",
                transform=ax.transAxes)
        ax.set_title(title, fontsize=10)
    ax.set_xlabel("v_pr - v_vsl [m/s]")
    ax.set_ylabel("controller cycles")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return diffs


def plot_mode_shares(per_mode, engaged, paper, path, title):
    """Shares of engaged time: the controller's mode (left) and the paper's rule (right)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    per_paper, no_limit = paper
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 3.4), dpi=110)
    panels = ((ax, [mode_name(m) for m in ENGAGED_MODES], [per_mode[m] for m in ENGAGED_MODES],
               [MODE_COLORS[m] for m in ENGAGED_MODES], "controller mode (u_safe < u_nom is CBF)"),
              (ax2, PAPER_MODES + ["no valid limit"], [per_paper[m] for m in PAPER_MODES] + [no_limit],
               [PAPER_COLORS[m] for m in PAPER_MODES] + [MODE_COLORS[1]],
               f"paper rule (v_ego vs posted limit, +-{PAPER_RULE_TOLERANCE_MPS:.2f} m/s)"))
    for a, names, secs, colors, sub in panels:
        shares = [100.0 * x / engaged if engaged else 0.0 for x in secs]
        bars = a.barh(names, shares, color=colors)
        for bar, share, sec in zip(bars, shares, secs):
            a.text(bar.get_width() + 1.0, bar.get_y() + bar.get_height() / 2, f"{share:.1f} %  ({sec:.0f} s)",
                   va="center", fontsize=9)
        a.set_xlim(0, 130)
        a.invert_yaxis()
        a.set_xlabel("share of engaged time [%]")
        a.set_title(sub, fontsize=9)
        a.grid(axis="x", alpha=0.3)
    fig.suptitle(f"{title}: engaged {engaged:.0f} s", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# --max-gap-s: at least one 50 Hz cycle, at most an hour (longer "gaps" are a different drive).
MAX_GAP_RANGE_S = (0.02, 3600.0)


def write_report(bag_path, out_dir, max_gap_s=0.5, progress_stream=sys.stderr):
    check_range("--max-gap-s", max_gap_s, *MAX_GAP_RANGE_S, unit="s")
    check_out_dir(out_dir)
    states = read_states(bag_path, progress_stream=progress_stream)
    with OutputDir(out_dir) as tmp:  # every file, or none of them
        return _write_report(states, bag_path, out_dir, tmp, max_gap_s)


def _share(x, engaged):
    return f"{100.0 * x / engaged:5.1f}" if engaged else "   --"


def _write_report(states, bag_path, out_dir, tmp, max_gap_s):
    per_mode, total, engaged, gaps = mode_durations(states, max_gap_s)
    paper = per_paper, no_limit = paper_rule_durations(states, max_gap_s)
    fcw = warning_episodes(states, "fcw", max_gap_s)
    hold = warning_episodes(states, "hold_back", max_gap_s)
    have_warning_fields = all(s["warning_fields"] for s in states)
    name = os.path.basename(bag_path)

    with open(os.path.join(tmp, "mode_shares.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mode", "seconds", "share_of_engaged"])
        for m in ENGAGED_MODES:
            w.writerow([mode_name(m), f"{per_mode[m]:.2f}", f"{per_mode[m] / engaged:.4f}" if engaged else ""])
    with open(os.path.join(tmp, "paper_rule_shares.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["paper_mode", "seconds", "share_of_engaged", "tolerance_mps"])
        for m, sec in [(m, per_paper[m]) for m in PAPER_MODES] + [("no valid limit", no_limit)]:
            w.writerow([m, f"{sec:.2f}", f"{sec / engaged:.4f}" if engaged else "",
                        f"{PAPER_RULE_TOLERANCE_MPS:.5f}"])
    with open(os.path.join(tmp, "warnings.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["kind", "start_s", "end_s", "seconds", "reason"])
        for kind, eps in (("fcw", fcw), ("hold_back", hold)):
            for start, end, sec, reason in eps:
                w.writerow([kind, f"{start:.3f}", f"{end:.3f}", f"{sec:.2f}", reason])
    lines = [f"post-drive report: {name}",
             f"drive: {total:.1f} s of controller data ({len(states)} cycles), engaged {engaged:.1f} s"
             f" ({100.0 * engaged / total if total else 0.0:.1f} %), disengaged {per_mode[0]:.1f} s",
             "share of engaged time per mode:"]
    for m in ENGAGED_MODES:
        lines.append(f"  {mode_name(m):<10} {_share(per_mode[m], engaged)} %  ({per_mode[m]:.1f} s)")
    lines.append(f"share of engaged time by the paper's rule (ego speed against the posted limit, "
                 f"tolerance {PAPER_RULE_TOLERANCE_MPS:.3f} m/s = {PAPER_RULE_TOLERANCE_MPS * MPH_PER_MPS:.1f} mph):")
    for m in PAPER_MODES:
        lines.append(f"  {m:<14} {_share(per_paper[m], engaged)} %  ({per_paper[m]:.1f} s)")
    lines.append(f"  {'no valid limit':<14} {_share(no_limit, engaged)} %  ({no_limit:.1f} s, no paper mode)")
    if not have_warning_fields:
        lines.append("forward-collision warnings and hold-back: not in this bag (recorded before the fields existed)")
    else:
        lines.append(f"forward-collision warnings: {len(fcw)} ({sum(e[2] for e in fcw):.1f} s)" +
                     "".join(f"\n  at {e[0] - states[0]['t_s']:.1f} s for {e[2]:.1f} s: {e[3]}" for e in fcw[:10]) +
                     (f"\n  ... and {len(fcw) - 10} more (warnings.csv)" if len(fcw) > 10 else ""))
        reasons = {}
        for e in hold:
            reasons[e[3]] = reasons.get(e[3], 0.0) + e[2]
        lines.append(f"holding back (stale or missing lead data, not the barrier acting on a lead): "
                     f"{len(hold)} times, {sum(e[2] for e in hold):.1f} s" +
                     "".join(f"\n  {sec:.1f} s: {r}" for r, sec in sorted(reasons.items(), key=lambda x: -x[1])))
    if gaps > 0:
        lines.append(f"gaps longer than {max_gap_s:g} s between controller cycles: {gaps:.1f} s, not counted")
    plot_mode_shares(per_mode, engaged, paper, os.path.join(tmp, "mode_shares.png"), f"{name}: time in each mode")
    plot_speed(states, os.path.join(tmp, "speed.png"), f"{name}: speeds and control mode")
    diffs = plot_vpr_minus_vsl(states, os.path.join(tmp, "vpr_minus_vsl.png"),
                               f"{name}: prevailing speed minus posted limit")
    lines.append(f"v_pr - v_vsl: {len(diffs)} cycles" +
                 (f", mean {sum(diffs) / len(diffs):+.2f} m/s, min {min(diffs):+.2f}, max {max(diffs):+.2f}"
                  if diffs else " (no cycle with both valid)"))
    lines.append(f"wrote {out_dir}/summary.txt, mode_shares.csv, paper_rule_shares.csv, warnings.csv, "
                 "mode_shares.png, speed.png, vpr_minus_vsl.png")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(tmp, "summary.txt"), "w") as f:
        f.write(text)
    return text, per_mode, engaged


def main(argv=None):
    p = OneLineParser(prog="report", description=__doc__.split("\n\n")[0])
    p.add_argument("bag", help="a bag with /middleway/state")
    p.add_argument("--out", required=True, help="output directory (created)")
    p.add_argument("--max-gap-s", type=float, default=0.5,
                   help="longer gaps between controller cycles are not counted (default 0.5)")
    args = p.parse_args(argv)
    try:
        text, _, _ = write_report(args.bag, args.out, args.max_gap_s)
    except CliInputError as e:
        print("report: error: " + " ".join(str(e).split()), file=sys.stderr)
        return 2
    sys.stdout.write(text)
    return 0
