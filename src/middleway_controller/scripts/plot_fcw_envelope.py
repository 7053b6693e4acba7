#!/usr/bin/python3
"""Plots the CSV of middleway_controller_fcw_envelope --csv: for every case of the grid that ends
in a collision without a driver, the warning's lead time before the driver's last chance (a
driver braking at -8 m/s^2 after 1.5 s of reaction), by lead deceleration and speed.

    devel/lib/middleway_controller/middleway_controller_fcw_envelope --csv /tmp/fcw.csv
    /usr/bin/python3 src/middleway_controller/scripts/plot_fcw_envelope.py /tmp/fcw.csv \\
        src/middleway_controller/doc/fcw_envelope.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    try:
        with open(argv[1]) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.stderr.write("cannot read %s: %s\n" % (argv[1], e.strerror))
        return 2
    try:
        cases = [{k: float(v) for k, v in r.items()} for r in rows]
    except (TypeError, ValueError):
        sys.stderr.write("%s: not a CSV of middleway_controller_fcw_envelope\n" % argv[1])
        return 2
    if not cases:
        sys.stderr.write("no rows in %s\n" % argv[1])
        return 2
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    headways = sorted({round((c["gap0_m"] - 15.0) / c["v0_mps"], 2) for c in cases})
    markers = dict(zip(headways, "os^v"))
    for c in cases:
        h = round((c["gap0_m"] - 15.0) / c["v0_mps"], 2)
        if c["collision"] and c["lead_time_s"] >= 0:
            axes[0].scatter(c["v0_mps"], c["lead_time_s"], c=[[-c["lead_decel_mps2"] / 9.0, 0.2, 0.4]],
                            marker=markers[h], s=40)
        elif c["collision"]:
            axes[0].scatter(c["v0_mps"], -0.2, c="k", marker="x", s=60)
    axes[0].axhline(0.0, color="r", lw=0.8)
    axes[0].set_xlabel("initial speed v0 (m/s)")
    axes[0].set_ylabel("lead time before the driver's last chance (s)")
    axes[0].set_title("collisions: warning lead time\n(colour: lead deceleration 5..9 m/s^2; marker: headway)")
    for h, m in markers.items():
        axes[0].scatter([], [], c="grey", marker=m, label="%.0f s headway + 15 m" % h)
    axes[0].legend(fontsize=8)
    decels = sorted({c["lead_decel_mps2"] for c in cases}, reverse=True)
    coll = [sum(1 for c in cases if c["lead_decel_mps2"] == d and c["collision"]) for d in decels]
    safe_warned = [sum(1 for c in cases if c["lead_decel_mps2"] == d and not c["collision"] and c["t_fcw_s"] >= 0)
                   for d in decels]
    safe = [sum(1 for c in cases if c["lead_decel_mps2"] == d and not c["collision"]) for d in decels]
    x = range(len(decels))
    axes[1].bar([i - 0.2 for i in x], coll, width=0.4, label="collision without a driver", color="tab:red")
    axes[1].bar([i + 0.2 for i in x], safe, width=0.4, label="no collision", color="tab:green")
    axes[1].bar([i + 0.2 for i in x], safe_warned, width=0.4, label="no collision, but warned", color="k")
    axes[1].set_xticks(list(x))
    axes[1].set_xticklabels(["%.0f" % d for d in decels])
    axes[1].set_xlabel("lead deceleration (m/s^2)")
    axes[1].set_ylabel("cases (6 speeds x 3 gaps)")
    axes[1].legend(fontsize=8)
    fig.suptitle("Forward-collision warning over the grid (TTC under the ACC's -3.5 m/s^2 < 6 s)")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=90)
    print("wrote %s" % argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
