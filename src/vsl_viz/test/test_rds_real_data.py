"""The RDS latency analysis on the two real I-24 mornings shipped in vsl_viz/data/rds:
the error grows with latency and the real-time error is close to the paper's 2.35 mph."""

import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from vsl_viz import rds  # noqa: E402

DATA = os.path.join(HERE, "..", "data", "rds")
PAPER_RT_STD_MPH = 2.35
FEW_MPH = 2.0


def run_probes(day, lane):
    field = rds.load_rds(os.path.join(DATA, day + ".csv"), lane)
    ts, xs = [], []
    for t0 in rds.probe_start_times(field, 120.0):
        t, x, _, _ = rds.drive_probe(field, t0, 70.0, 53.0)
        ts.append(t)
        xs.append(x)
    return field, rds.analyse(field, np.concatenate(ts), np.concatenate(xs),
                              [0.0, 60.0, 120.0, 300.0])


@pytest.mark.parametrize("day", ["2024-07-08", "2024-07-09"])
@pytest.mark.parametrize("lane", [1, 2])
def test_error_grows_with_latency_and_real_time_is_near_the_paper(day, lane):
    field, res = run_probes(day, lane)
    std = [res["stats"][L]["std_mph"] for L in (0.0, 60.0, 120.0, 300.0)]
    assert std[0] < std[1] < std[2] < std[3], std
    assert abs(std[0] - PAPER_RT_STD_MPH) < FEW_MPH, std
    # the p95 of |error| grows as well, and the scored sample is most of the morning
    p95 = [res["stats"][L]["p95_abs_mph"] for L in (0.0, 60.0, 120.0, 300.0)]
    assert p95[0] < p95[1] < p95[2] < p95[3], p95
    assert res["points_scored"] > 0.9 * res["points"] > 50000


# The quirks written down in data/rds/PROVENANCE.md, counted by the loader.
@pytest.mark.parametrize("day,lane,blank,negative,over_100,absent,gap_bins,zero", [
    ("2024-07-08", 1, 2, 0, 3, 637, 13, 0),
    ("2024-07-08", 2, 2, 34, 0, 637, 13, 2),
    ("2024-07-08", 4, 2, 0, 2, 637, 13, 0),
    ("2024-07-09", 1, 17, 0, 0, 0, 0, 0),
    ("2024-07-09", 2, 13, 24, 0, 0, 0, 1),
    ("2024-07-09", 4, 13, 1, 9, 0, 0, 1),
])
def test_shipped_mornings_have_the_documented_quirks(day, lane, blank, negative, over_100,
                                                      absent, gap_bins, zero):
    q = rds.load_rds(os.path.join(DATA, day + ".csv"), lane).quality
    assert (q["stations"], q["bins"]) == (49, 480)
    assert (q["blank_speed"], q["negative_speed"], q["over_100_mph"], q["absent_bins"],
            q["whole_corridor_gap_bins"], q["zero_speed_kept"]) == \
        (blank, negative, over_100, absent, gap_bins, zero)
    assert q["unusable_cells"] == blank + negative + over_100 + absent


def test_station_dropouts_of_the_first_morning():
    q = rds.load_rds(os.path.join(DATA, "2024-07-08.csv"), 1).quality
    # every station drops out in the whole-corridor gap; MM 56.99 once more: blank at
    # 12:22:00 and 12:22:30 UTC
    assert q["station_dropouts"] == 50
    alone = [d for d in q["dropout_list"] if not d["whole_corridor_gap"]]
    assert alone == [{"station_mm": 56.99, "from_bin_end_s": 1720441320.0, "bins": 2,
                      "whole_corridor_gap": False}]
