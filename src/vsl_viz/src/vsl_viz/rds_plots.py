"""PNG figures of the RDS latency analysis (matplotlib, Agg backend: no display needed)."""

import datetime

import numpy as np

from .rds import latency_label

import matplotlib
matplotlib.use("Agg")
import matplotlib.dates as mdates  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

try:  # the corridor's local time (CDT/CST) on the axes; UTC when no tz database
    from zoneinfo import ZoneInfo
    LOCAL_TZ = ZoneInfo("America/Chicago")
    LOCAL_TZ_NAME = "Nashville local time"
except Exception:  # pragma: no cover - depends on the machine's tzdata
    LOCAL_TZ = datetime.timezone.utc
    LOCAL_TZ_NAME = "UTC"

COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"]


def _dates(t_s):
    return [datetime.datetime.fromtimestamp(float(t), tz=LOCAL_TZ) for t in t_s]


def _time_axis(ax):
    ax.xaxis.set_major_formatter(mdates.DateFormatter("%H:%M", tz=LOCAL_TZ))
    ax.set_xlabel("time (%s)" % LOCAL_TZ_NAME)


def plot_trajectory(path, result, mask, title, latencies_s):
    """Estimates over time along one trajectory (ideal vs real time vs latencies) and the
    trajectory's mile marker; points without an estimate are gaps, not interpolated."""
    t = result["t_s"][mask]
    d = _dates(t)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(10, 7), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    ax.plot(d, result["ideal"][mask], color="black", lw=2.2, label="ideal (4 points around)")
    for k, L in enumerate(latencies_s):
        ax.plot(d, result["estimates"][L][mask], color=COLORS[k % len(COLORS)], lw=1.2,
                label=latency_label(L))
    ax.set_ylabel("estimated speed (mph)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=9)
    ax2.plot(d, result["x_mm"][mask], color="gray")
    ax2.set_ylabel("mile marker")
    ax2.grid(alpha=0.3)
    _time_axis(ax2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_error_distributions(path, result, title, latencies_s, paper_std=None):
    """Distribution of the error (estimate - ideal) per latency, on the common scored points."""
    common = result["common"]
    latencies_s = [L for L in latencies_s if result["stats"][L]["n"] > 0]
    errs = [result["estimates"][L][common] - result["ideal"][common] for L in latencies_s]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5))
    lim = max([5.0] + [float(np.percentile(np.abs(e), 99.5)) for e in errs if e.size])
    bins = np.linspace(-lim, lim, 81)
    for k, (L, e) in enumerate(zip(latencies_s, errs)):
        s = result["stats"][L]
        lab = "%s: std %.2f mph" % (latency_label(L), s["std_mph"] or float("nan"))
        if paper_std and L in paper_std:
            lab += " (paper %.2f)" % paper_std[L]
        ax.hist(e, bins=bins, histtype="step", lw=1.6, density=True,
                color=COLORS[k % len(COLORS)], label=lab)
    ax.set_xlabel("error of the estimate vs ideal (mph)")
    ax.set_ylabel("density")
    ax.set_title(title)
    ax.legend(fontsize=9)
    ax.grid(alpha=0.3)
    ax2.boxplot(errs, labels=[latency_label(L) for L in latencies_s], whis=(2.5, 97.5),
                showfliers=False)
    ax2.axhline(0, color="gray", lw=0.8)
    ax2.set_ylabel("error (mph); box: quartiles, whiskers: 2.5-97.5 %")
    ax2.set_title("n = %d trajectory points (1 Hz)" % int(common.sum()))
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_speed_field(path, field, result, highlight_mask, title):
    """Space-time speed field of the lane (unusable cells hatched grey) with the trajectories."""
    fig, ax = plt.subplots(figsize=(12, 5.5))
    edges_t = np.concatenate([[field.bin_end_s[0] - 30.0], field.bin_end_s])
    mm = field.station_mm
    mid = (mm[1:] + mm[:-1]) / 2
    edges_x = np.concatenate([[mm[0] - (mid[0] - mm[0])], mid, [mm[-1] + (mm[-1] - mid[-1])]])
    tn = mdates.date2num(_dates(edges_t))
    ax.set_facecolor("#bbbbbb")  # unusable cells show the background
    data = np.ma.masked_invalid(field.speed_mph)
    cmap = plt.get_cmap("RdYlGn").copy()
    mesh = ax.pcolormesh(tn, edges_x, data, cmap=cmap, vmin=0, vmax=80, shading="flat")
    fig.colorbar(mesh, ax=ax, label="lane %s speed (mph); grey = unusable" % field.lane)
    ids = result.get("traj_ids")
    t, x = result["t_s"], result["x_mm"]
    if ids is not None:
        for tid in np.unique(ids):
            m = ids == tid
            ax.plot(mdates.date2num(_dates(t[m][::30])), x[m][::30], color="black", lw=0.4,
                    alpha=0.5)
    m = highlight_mask
    ax.plot(mdates.date2num(_dates(t[m][::5])), x[m][::5], color="blue", lw=2.0,
            label="trajectory of the estimates plot")
    ax.xaxis_date(tz=LOCAL_TZ)
    _time_axis(ax)
    ax.set_ylabel("mile marker (westbound: downwards)")
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
