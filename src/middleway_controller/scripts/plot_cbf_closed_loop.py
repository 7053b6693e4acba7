#!/usr/bin/python3
"""Plots the CSV of cbf_closed_loop_trace (src/tools): gap, time-gap barrier h and command over time
for a lead braking from 30 m/s to rest at 75 m (the safe set's edge at 2 s + 15 m).

    devel/lib/middleway_controller/cbf_closed_loop_trace > /tmp/cbf.csv
    /usr/bin/python3 src/middleway_controller/scripts/plot_cbf_closed_loop.py /tmp/cbf.csv \\
        src/middleway_controller/doc/cbf_closed_loop.png
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    runs = defaultdict(lambda: defaultdict(list))
    with open(argv[1]) as f:
        for row in csv.DictReader(f):
            for k in ("t_s", "gap_m", "h_m", "u_mps2"):
                runs[row["case"]][k].append(float(row[k]))
    if not runs:
        sys.stderr.write("no rows in %s\n" % argv[1])
        return 1
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for name, r in runs.items():
        axes[0].plot(r["t_s"], r["gap_m"], label="%s (worst gap %.2f m)" % (name, min(r["gap_m"])))
        axes[1].plot(r["t_s"], r["h_m"], label=name)
        axes[2].plot(r["t_s"], r["u_mps2"], label=name)
    axes[0].axhline(0.0, color="k", lw=0.8)
    axes[0].set_ylabel("gap s (m)")
    axes[0].legend(fontsize=8)
    axes[1].axhline(0.0, color="k", lw=0.8)
    axes[1].set_ylabel("h = s - (2 v + 15) (m)")
    axes[2].axhline(-3.5, color="r", lw=0.8, ls="--")
    axes[2].set_ylabel("u (m/s^2)")
    axes[2].set_xlabel("t (s); lead brakes from t = 2 s")
    fig.suptitle("CBF (k 0.1, t_min 2 s, s_min 15 m) + u_ca, clamp [-3.5, 2]: ego 30 m/s, 75 m behind")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=90)
    print("wrote %s" % argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
