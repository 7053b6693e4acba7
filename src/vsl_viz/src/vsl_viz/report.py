"""Post-drive review of a middleway bag: the share of engaged time in each control mode (the
paper's headline figure) and plots of the speeds and of v_pr - v_vsl.

    rosrun vsl_viz report BAG --out DIR

Needs /middleway/state (middleway_controller/MiddlewayState) in the bag; time is taken from the
message stamps. Writes DIR/summary.txt, DIR/mode_shares.csv, DIR/mode_shares.png, DIR/speed.png,
DIR/vpr_minus_vsl.png.
"""
import csv
import math
import os
import sys
import time

from .cli_io import CliInputError, OneLineParser, OutputDir, check_out_dir, check_range

MODE_NAMES = ["Disengaged", "Normal", "VSL", "Middleway", "CBF"]
ENGAGED_MODES = [1, 2, 3, 4]
# The palette of the rviz view (include/vsl_viz/drive_scene.h, modeColor).
MODE_COLORS = {0: "#999999", 1: "#5999ff", 2: "#ff594d", 3: "#4de666", 4: "#ff991a"}
MPH_PER_MPS = 3600.0 / 1609.344
STATE_TOPIC = "/middleway/state"
STATE_TYPE = "middleway_controller/MiddlewayState"


class ReportError(CliInputError):
    """A problem with the input the user must fix; printed as one line, exit 2."""


def mode_name(mode):
    return MODE_NAMES[mode] if 0 <= mode < len(MODE_NAMES) else f"mode {mode}"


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


def mode_durations(states, max_gap_s=0.5):
    """Seconds in each mode (engaged cycles only for modes 1-4), the drive's total, the
    engaged total and the time in gaps longer than max_gap_s (not counted: no data there).
    Each state holds until the next one."""
    dts = [b["t_s"] - a["t_s"] for a, b in zip(states, states[1:])]
    typical = sorted(dts)[len(dts) // 2] if dts else 0.0
    per_mode = {m: 0.0 for m in range(len(MODE_NAMES))}
    total = engaged = gaps = 0.0
    for s, dt in zip(states, dts + [typical]):
        if dt > max_gap_s:
            gaps += dt
            continue
        total += dt
        mode = s["mode"] if s["engaged"] else 0
        per_mode[mode] = per_mode.get(mode, 0.0) + dt
        if mode != 0:
            engaged += dt
    return per_mode, total, engaged, gaps


def mode_runs(states):
    """Contiguous (start_s, end_s, mode) runs, mode 0 when not engaged."""
    runs = []
    for s, nxt in zip(states, states[1:] + [None]):
        mode = s["mode"] if s["engaged"] else 0
        end = nxt["t_s"] if nxt else s["t_s"]
        if runs and runs[-1][2] == mode:
            runs[-1][1] = end
        else:
            runs.append([s["t_s"], end, mode])
    return runs


def plot_speed(states, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    t0 = states[0]["t_s"]
    span_s = states[-1]["t_s"] - t0
    scale, unit = (60.0, "min") if span_s > 600 else (1.0, "s")
    t = [(s["t_s"] - t0) / scale for s in states]
    fig, ax = plt.subplots(figsize=(11, 4.8), dpi=110)
    used = set()
    for start, end, mode in mode_runs(states):
        ax.axvspan((start - t0) / scale, (end - t0) / scale, color=MODE_COLORS.get(mode, "#ffffff"),
                   alpha=0.22, lw=0)
        used.add(mode)
    ax.plot(t, [s["v_vsl"] for s in states], color="red", lw=2.0, label="v_vsl (posted limit)")
    ax.plot(t, [s["v_pr"] for s in states], color="green", lw=1.4, label="v_pr (prevailing)")
    ax.plot(t, [s["v_des"] for s in states], color="gold", lw=2.0, label="v_des (setpoint)")
    ax.plot(t, [s["v_ego"] for s in states], color="black", lw=1.4, label="v (ego)")
    ax.set_xlabel(f"time since start [{unit}]")
    ax.set_ylabel("speed [m/s]")
    ax.set_xlim(t[0], t[-1])
    ax.grid(alpha=0.3)
    mph = ax.secondary_yaxis("right", functions=(lambda v: v * MPH_PER_MPS, lambda v: v / MPH_PER_MPS))
    mph.set_ylabel("speed [mph]")
    lines = ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    ax.add_artist(lines)
    ax.legend(handles=[Patch(color=MODE_COLORS[m], alpha=0.35, label=mode_name(m)) for m in sorted(used)],
              loc="lower right", fontsize=8, title="mode", title_fontsize=8, framealpha=0.9)
    ax.set_title(title, fontsize=10)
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


def plot_mode_shares(per_mode, engaged, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.2), dpi=110)
    names = [mode_name(m) for m in ENGAGED_MODES]
    shares = [100.0 * per_mode[m] / engaged if engaged else 0.0 for m in ENGAGED_MODES]
    bars = ax.barh(names, shares, color=[MODE_COLORS[m] for m in ENGAGED_MODES])
    for bar, share, m in zip(bars, shares, ENGAGED_MODES):
        ax.text(bar.get_width() + 1.0, bar.get_y() + bar.get_height() / 2, f"{share:.1f} %  ({per_mode[m]:.0f} s)",
                va="center", fontsize=9)
    ax.set_xlim(0, 115)
    ax.invert_yaxis()
    ax.set_xlabel("share of engaged time [%]")
    ax.set_title(f"{title}\nengaged {engaged:.0f} s", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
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


def _write_report(states, bag_path, out_dir, tmp, max_gap_s):
    per_mode, total, engaged, gaps = mode_durations(states, max_gap_s)
    name = os.path.basename(bag_path)

    with open(os.path.join(tmp, "mode_shares.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mode", "seconds", "share_of_engaged"])
        for m in ENGAGED_MODES:
            w.writerow([mode_name(m), f"{per_mode[m]:.2f}", f"{per_mode[m] / engaged:.4f}" if engaged else "nan"])
    lines = [f"post-drive report: {name}",
             f"drive: {total:.1f} s of controller data ({len(states)} cycles), engaged {engaged:.1f} s"
             f" ({100.0 * engaged / total if total else 0.0:.1f} %), disengaged {per_mode[0]:.1f} s",
             "share of engaged time per mode:"]
    for m in ENGAGED_MODES:
        share = f"{100.0 * per_mode[m] / engaged:5.1f}" if engaged else "   --"
        lines.append(f"  {mode_name(m):<10} {share} %  ({per_mode[m]:.1f} s)")
    if gaps > 0:
        lines.append(f"gaps longer than {max_gap_s:g} s between controller cycles: {gaps:.1f} s, not counted")
    plot_mode_shares(per_mode, engaged, os.path.join(tmp, "mode_shares.png"), f"{name}: time in each mode")
    plot_speed(states, os.path.join(tmp, "speed.png"), f"{name}: speeds and control mode")
    diffs = plot_vpr_minus_vsl(states, os.path.join(tmp, "vpr_minus_vsl.png"),
                               f"{name}: prevailing speed minus posted limit")
    lines.append(f"v_pr - v_vsl: {len(diffs)} cycles" +
                 (f", mean {sum(diffs) / len(diffs):+.2f} m/s, min {min(diffs):+.2f}, max {max(diffs):+.2f}"
                  if diffs else " (no cycle with both valid)"))
    lines.append(f"wrote {out_dir}/summary.txt, mode_shares.csv, mode_shares.png, speed.png, vpr_minus_vsl.png")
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
