"""Unit tests of the RDS latency core (vsl_viz.rds) on small hand-made speed fields whose
answers are known by hand."""

import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
from vsl_viz import rds  # noqa: E402

T0 = 1000.0


def grid_field(speed, stations=(60.0, 61.0, 62.0)):
    speed = np.asarray(speed, dtype=float)
    bins = T0 + rds.BIN_S * np.arange(speed.shape[1])
    return rds.SpeedField(stations, bins, speed, lane=1, source="hand-made")


def linear_field():
    # v[s, b] = 50 + 10 s + 2 b : stations 60, 61, 62; bins end 1000, 1030, ..., 1120
    s = np.arange(3)[:, None]
    b = np.arange(5)[None, :]
    return grid_field(50.0 + 10.0 * s + 2.0 * b)


def test_ideal_is_mean_of_the_four_points_around():
    f = linear_field()
    est, why = rds.estimate_ideal(f, [60.5], [1045.0])
    # stations 60, 61 (s 0, 1) x bins ending 1030, 1060 (b 1, 2): 52, 62, 54, 64
    assert est[0] == pytest.approx(58.0)
    assert why[0] == ""


def test_real_time_is_mean_of_two_stations_at_newest_reported_bin():
    f = linear_field()
    est, _ = rds.estimate_with_latency(f, [60.5], [1045.0], 0.0)
    assert est[0] == pytest.approx(57.0)  # bin ending 1030: 52 and 62
    # at exactly a bin's end the bin is reported
    est, _ = rds.estimate_with_latency(f, [60.5], [1060.0], 0.0)
    assert est[0] == pytest.approx(59.0)  # bin ending 1060: 54 and 64
    est, _ = rds.estimate_with_latency(f, [60.5], [1059.9], 0.0)
    assert est[0] == pytest.approx(57.0)


def test_latency_uses_newest_bin_at_or_before_t_minus_l():
    f = linear_field()
    est, _ = rds.estimate_with_latency(f, [61.5], [1045.0], 30.0)  # t - L = 1015 -> bin 1000
    assert est[0] == pytest.approx(65.0)  # 60 and 70
    est, why = rds.estimate_with_latency(f, [61.5], [1045.0], 60.0)  # 985: nothing reported
    assert math.isnan(est[0]) and why[0] == rds.REASON_NO_BIN
    est, _ = rds.estimate_with_latency(f, [61.5], [1120.0], 90.0)  # 1030 exactly
    assert est[0] == pytest.approx(67.0)


def test_station_brackets_at_and_outside_the_station_range():
    f = linear_field()
    # on a station: the bracket that starts there; on the last station: the last bracket
    est, _ = rds.estimate_with_latency(f, [61.0, 62.0, 60.0], [1000.0] * 3, 0.0)
    assert est.tolist() == pytest.approx([65.0, 65.0, 55.0])
    est, why = rds.estimate_with_latency(f, [59.99, 62.01], [1000.0] * 2, 0.0)
    assert np.isnan(est).all()
    assert list(why) == [rds.REASON_OUTSIDE_STATIONS] * 2


def test_ideal_needs_the_next_bin_and_time_inside_the_file():
    f = linear_field()
    est, why = rds.estimate_ideal(f, [60.5, 60.5, 60.5], [999.0, 1120.0, 1200.0])
    assert np.isnan(est).all()
    assert list(why) == [rds.REASON_NO_BIN] * 3
    est, _ = rds.estimate_ideal(f, [60.5], [1119.0])
    assert est[0] == pytest.approx((56 + 66 + 58 + 68) / 4.0)


def test_an_unusable_point_gives_no_estimate_and_is_not_interpolated():
    v = 50.0 + 10.0 * np.arange(3)[:, None] + 2.0 * np.arange(5)[None, :]
    v[1, 3] = np.nan
    f = grid_field(v)
    x, t = [60.5], [1100.0]  # newest bin ends 1090 (b 3)
    rt, why_rt = rds.estimate_with_latency(f, x, t, 0.0)
    ideal, why_ideal = rds.estimate_ideal(f, x, t)
    assert math.isnan(rt[0]) and why_rt[0] == rds.REASON_UNUSABLE
    assert math.isnan(ideal[0]) and why_ideal[0] == rds.REASON_UNUSABLE
    late, _ = rds.estimate_with_latency(f, x, t, 30.0)  # bin 1060 is fine
    assert late[0] == pytest.approx(59.0)
    # the bracket 61-62 uses station 61 too: no estimate there either
    rt2, _ = rds.estimate_with_latency(f, [61.5], t, 0.0)
    assert math.isnan(rt2[0])


def test_analyse_on_a_field_falling_in_time_has_known_errors():
    # Constant in space, falling 2 mph per bin: inside bin interval j the ideal is
    # v_j - 1, real time v_j (+1), 30 s latency v_(j-1) (+3), 60 s v_(j-2) (+5).
    n_bins = 20
    v = np.tile(80.0 - 2.0 * np.arange(n_bins), (3, 1))
    f = grid_field(v)
    t = np.arange(T0, T0 + rds.BIN_S * (n_bins - 1), 1.0)
    x = np.full(t.size, 60.7)
    res = rds.analyse(f, t, x, [0.0, 30.0, 60.0])
    for L, expected in ((0.0, 1.0), (30.0, 3.0), (60.0, 5.0)):
        s = res["stats"][L]
        assert s["mean_mph"] == pytest.approx(expected)
        assert s["std_mph"] == pytest.approx(0.0, abs=1e-9)
        assert s["p95_abs_mph"] == pytest.approx(expected)
    # the common set drops the first 60 s where the 60 s latency has nothing reported
    assert res["points_scored"] == t.size - 60
    assert res["excluded"]["latency_60s"] == {rds.REASON_NO_BIN: 60}
    assert res["stats"][0.0]["n_own"] == t.size


def test_error_stats_by_hand():
    s = rds.error_stats([1.0, -1.0, 3.0, -3.0, float("nan")])
    assert s["n"] == 4
    assert s["std_mph"] == pytest.approx(math.sqrt(5.0))
    assert s["mean_mph"] == pytest.approx(0.0)
    assert s["mean_abs_mph"] == pytest.approx(2.0)
    assert s["p95_abs_mph"] == pytest.approx(3.0)
    assert rds.error_stats([])["std_mph"] is None


def test_probe_through_a_constant_field_takes_distance_over_speed():
    f = rds.SpeedField(np.arange(53.0, 71.0), T0 + 30.0 * np.arange(200),
                       np.full((18, 200), 60.0))
    t, x, fallback_s, finished = rds.drive_probe(f, T0, from_mm=70.0, to_mm=53.0)
    assert finished and fallback_s == 0.0
    assert x[0] == 70.0 and x[-1] == pytest.approx(53.0)
    assert t[-1] - t[0] == pytest.approx(17 * 60.0, abs=1.0)  # 17 miles at 60 mph
    assert np.all(np.diff(x) <= 0)
    res = rds.analyse(f, t, x, [0.0, 60.0])
    assert res["stats"][0.0]["std_mph"] == pytest.approx(0.0)
    assert res["stats"][60.0]["mean_mph"] == pytest.approx(0.0)


def test_probe_holds_its_speed_over_unusable_data_and_counts_it():
    v = np.full((18, 200), 60.0)
    v[:, 10:14] = np.nan  # whole-corridor gap of 4 bins
    f = rds.SpeedField(np.arange(53.0, 71.0), T0 + 30.0 * np.arange(200), v)
    t, x, fallback_s, finished = rds.drive_probe(f, T0, from_mm=70.0, to_mm=53.0)
    assert finished
    # the probe sees the gap when any of its 4 points lies in it: bins 9..13 -> 150 s
    assert fallback_s == pytest.approx(150.0)
    assert t[-1] - t[0] == pytest.approx(17 * 60.0, abs=1.0)


def test_probe_start_times_every_two_minutes():
    f = rds.SpeedField([60.0, 61.0], T0 + 30.0 * np.arange(20), np.full((2, 20), 50.0))
    starts = rds.probe_start_times(f, 120.0)
    assert starts.tolist() == [T0, T0 + 120, T0 + 240, T0 + 360, T0 + 480]


def test_parse_latencies():
    assert rds.parse_latencies("0,60,120,300") == [0.0, 60.0, 120.0, 300.0]
    assert rds.parse_latencies("300, 0,60,60") == [0.0, 60.0, 300.0]
    for bad in ("", "a,b", "-5", "nan"):
        with pytest.raises(rds.RdsInputError):
            rds.parse_latencies(bad)


# -- the loader and its bad-data rule -----------------------------------------------------

HEADER = ("tdot_milemarker,time_unix_fix,lane1_speed,lane1_volume,lane1_occ,lane2_speed,"
          "lane2_volume,lane2_occ,lane3_speed,lane3_volume,lane3_occ,lane4_speed,lane4_volume,"
          "lane4_occ,milemarker\n")


def write_csv(tmp_path, rows, header=HEADER):
    p = tmp_path / "rds.csv"
    with open(p, "w") as fh:
        fh.write(header)
        for mm, t, s1, s2 in rows:
            fh.write("%s,%s,%s,5,5,%s,5,5,60,5,5,60,5,5,%s\n" % (mm, t, s1, s2, mm))
    return str(p)


def test_loader_applies_and_counts_the_bad_data_rule(tmp_path):
    rows = []
    for mm in (60.0, 60.5, 61.0):
        for b in range(6):
            rows.append([mm, 1000 + 30 * b, 55.0, 50.0])
    rows[1][2] = -12.0          # 60.0, bin 1: negative
    rows[2][2] = 104.0          # 60.0, bin 2: over 100 mph
    rows[7][2] = ""             # 60.5, bin 1: blank
    rows[8][2] = ""             # 60.5, bin 2: blank  -> with bin 1: a dropout of 2 bins
    rows[13][2] = 0.0           # 61.0, bin 1: 0 mph is kept
    del rows[16]                # 61.0, bin 4: absent
    p = write_csv(tmp_path, rows)
    f = rds.load_rds(p, lane=1)
    q = f.quality
    assert (q["negative_speed"], q["over_100_mph"], q["blank_speed"], q["absent_bins"]) == \
        (1, 1, 2, 1)
    assert q["zero_speed_kept"] == 1
    assert q["unusable_cells"] == 5 and q["usable_cells"] == 13
    assert q["whole_corridor_gap_bins"] == 0
    # 60.0 bins 1-2 and 60.5 bins 1-2 are runs of 2: two dropouts; 61.0 bin 4 alone is not
    assert q["station_dropouts"] == 2 and q["station_dropout_bins"] == 4
    assert np.isnan(f.speed_mph[0, 1]) and np.isnan(f.speed_mph[0, 2])
    assert np.isnan(f.speed_mph[1, 1]) and np.isnan(f.speed_mph[2, 4])
    assert f.speed_mph[2, 1] == 0.0 and f.speed_mph[0, 3] == 55.0
    # lane 2 of the same file is clean
    f2 = rds.load_rds(p, lane=2)
    assert f2.quality["unusable_cells"] == 1  # only the absent row
    assert f2.station_mm.tolist() == [60.0, 60.5, 61.0]
    assert f2.bin_end_s.tolist() == [1000.0 + 30 * b for b in range(6)]


def test_loader_conflicting_duplicates_are_unusable(tmp_path):
    rows = [[60.0, 1000, 50, 50], [60.0, 1030, 50, 50], [61.0, 1000, 50, 50],
            [61.0, 1030, 50, 50], [61.0, 1030, 52, 50], [60.0, 1000, 50, 50]]
    f = rds.load_rds(write_csv(tmp_path, rows), lane=1)
    assert f.quality["duplicate_cells"] == 2
    assert f.quality["conflicting_duplicates"] == 1
    assert np.isnan(f.speed_mph[1, 1]) and f.speed_mph[0, 0] == 50.0


def test_loader_refuses_bad_input_with_a_reason(tmp_path):
    with pytest.raises(rds.RdsInputError, match="cannot read"):
        rds.load_rds(str(tmp_path / "nope.csv"))
    with pytest.raises(rds.RdsInputError, match="--lane"):
        rds.load_rds(write_csv(tmp_path, [[60, 1000, 1, 1], [61, 1030, 1, 1]]), lane=5)
    p = tmp_path / "cols.csv"
    p.write_text("milemarker,time_unix_fix\n60,1000\n")
    with pytest.raises(rds.RdsInputError, match="missing column.*lane1_speed"):
        rds.load_rds(str(p))
    p.write_text("time_unix_fix,lane1_speed\n1000,50\n")
    with pytest.raises(rds.RdsInputError, match="missing column.*tdot_milemarker"):
        rds.load_rds(str(p))
    p.write_text("")
    with pytest.raises(rds.RdsInputError, match="empty"):
        rds.load_rds(str(p))
    bad = write_csv(tmp_path, [[60, 1000, 50, 50], [61, 1000, "fast", 50]])
    with pytest.raises(rds.RdsInputError, match=r":3: lane1_speed is not a number"):
        rds.load_rds(bad)
    off = write_csv(tmp_path, [[60, 1000, 50, 50], [61, 1015, 50, 50]])
    with pytest.raises(rds.RdsInputError, match="not on the 30 s grid"):
        rds.load_rds(off)
    one = write_csv(tmp_path, [[60, 1000, 50, 50], [60, 1030, 50, 50]])
    with pytest.raises(rds.RdsInputError, match="at least 2 stations"):
        rds.load_rds(one)


def test_loader_falls_back_to_the_tdot_label_without_milemarker(tmp_path):
    p = tmp_path / "tdot.csv"
    p.write_text("tdot_milemarker,time_unix_fix,lane1_speed\n60.1,1000,50\n60.6,1000,52\n"
                 "60.1,1030,54\n60.6,1030,56\n")
    f = rds.load_rds(str(p), 1)
    assert f.station_mm.tolist() == [60.1, 60.6]
    assert f.speed_mph.tolist() == [[50.0, 54.0], [52.0, 56.0]]
