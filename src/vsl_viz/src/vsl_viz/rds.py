"""Roadside radar (RDS) speed field and the latency analysis of the middleway paper.

ROS-free core of ``rosrun vsl_viz rds_latency``: load an RDS file (30 s bins per station and
lane, mph), filter bad data by a written-down rule, estimate the prevailing speed along a
trajectory in the paper's three ways, drive virtual probes through the field, and summarise
the estimation error per latency.

Conventions:
- positions are I-24 mile markers (mi), westbound travel means decreasing mile marker;
- times are unix seconds (UTC); a bin's time stamp is the END of its 30 s interval, i.e. the
  moment the bin is reported;
- speeds are mph throughout (the unit of the data and of the paper's figures).

Bad-data rule (counted in ``SpeedField.quality``, never interpolated over):
- a speed is unusable when it is blank/NaN, negative, or above ``MAX_VALID_SPEED_MPH``
  (100 mph); 0 mph is kept (a vehicle standing on the sensor in stop-and-go);
- a (station, bin) with no row in the file is unusable ("absent bin");
- an estimate that needs an unusable point is not made: that trajectory point is excluded
  from the statistics and counted under the reason ``unusable_rds_point``;
- a run of >= ``DROPOUT_MIN_BINS`` consecutive unusable bins at one station is counted as a
  station dropout (it is already excluded point by point; the count tells how much).
"""

import csv
import math
import os
import re

import numpy as np

from .cli_io import CliInputError

BIN_S = 30.0
MAX_VALID_SPEED_MPH = 100.0
DROPOUT_MIN_BINS = 2
LANES = (1, 2, 3, 4)
MAX_LATENCY_S = 3600.0  # the paper's longest is 300 s; an hour is far past any use
MAX_LATENCIES = 20

# Reasons a trajectory point gets no estimate (the keys of the exclusion counts).
REASON_OUTSIDE_STATIONS = "outside_station_range"
REASON_NO_BIN = "no_bin_at_time"
REASON_UNUSABLE = "unusable_rds_point"


class RdsInputError(CliInputError):
    """The RDS file (or an argument about it) cannot be used; the message says why."""


class SpeedField:
    """Speeds on a station x bin grid; NaN where the data is unusable.

    station_mm: (S,) ascending station mile markers
    bin_end_s: (T,) bin end times, uniform BIN_S apart
    speed_mph: (S, T), NaN where unusable
    quality: counts of the bad-data rule (see module doc)
    """

    def __init__(self, station_mm, bin_end_s, speed_mph, quality=None, lane=None, source=None):
        self.station_mm = np.asarray(station_mm, dtype=float)
        self.bin_end_s = np.asarray(bin_end_s, dtype=float)
        self.speed_mph = np.asarray(speed_mph, dtype=float)
        if self.station_mm.ndim != 1 or self.station_mm.size < 2:
            raise RdsInputError("the speed field needs at least 2 stations")
        if np.any(np.diff(self.station_mm) <= 0):
            raise RdsInputError("station mile markers must be strictly ascending")
        if self.bin_end_s.ndim != 1 or self.bin_end_s.size < 2:
            raise RdsInputError("the speed field needs at least 2 time bins")
        if not np.allclose(np.diff(self.bin_end_s), BIN_S):
            raise RdsInputError("bins must be uniformly %g s apart" % BIN_S)
        if self.speed_mph.shape != (self.station_mm.size, self.bin_end_s.size):
            raise RdsInputError("speed grid shape %s does not match %d stations x %d bins"
                                % (self.speed_mph.shape, self.station_mm.size, self.bin_end_s.size))
        self.quality = dict(quality or {})
        self.lane = lane
        self.source = source

    @property
    def t0_s(self):
        return float(self.bin_end_s[0])

    @property
    def t_end_s(self):
        return float(self.bin_end_s[-1])

    # -- indexing -------------------------------------------------------------------------
    def station_bracket(self, x_mm):
        """Index i of the stations [i, i+1] around each x; -1 outside the station range."""
        x = np.asarray(x_mm, dtype=float)
        i = np.searchsorted(self.station_mm, x, side="right") - 1
        i = np.where(x == self.station_mm[-1], self.station_mm.size - 2, i)
        ok = (x >= self.station_mm[0]) & (x <= self.station_mm[-1]) & np.isfinite(x)
        return np.where(ok, i, -1)

    def newest_bin(self, t_s):
        """Index of the newest bin reported at or before t (bin end <= t); -1 before the first
        bin, and -1 after the last bin + BIN_S (the file says nothing about that time)."""
        t = np.asarray(t_s, dtype=float)
        with np.errstate(invalid="ignore"):
            j = np.floor((t - self.t0_s) / BIN_S + 1e-9)
        j = np.where(np.isfinite(j), j, -1).astype(int)
        ok = (j >= 0) & (j <= self.bin_end_s.size - 1) & (t < self.t_end_s + BIN_S)
        return np.where(ok, j, -1)


def _mean_of(field, idx_s, idx_t, need):
    """Mean of field.speed_mph at the given index pairs; NaN where any is unusable.

    idx_s, idx_t: lists of (N,) index arrays (one per point to average), -1 = not available.
    need: (N,) bool, False where the caller already knows no estimate exists.
    """
    n = need.size
    vals = np.full((len(idx_s), n), np.nan)
    for k, (si, ti) in enumerate(zip(idx_s, idx_t)):
        ok = need & (si >= 0) & (ti >= 0)
        vals[k, ok] = field.speed_mph[si[ok], ti[ok]]
    with np.errstate(invalid="ignore"):
        return vals.mean(axis=0)  # NaN propagates: one unusable point -> no estimate


def _reasons(est, in_space, in_time):
    """Per-point reason code: '' where est exists."""
    out = np.full(est.shape, "", dtype=object)
    out[~np.isfinite(est)] = REASON_UNUSABLE
    out[~in_time] = REASON_NO_BIN
    out[~in_space] = REASON_OUTSIDE_STATIONS
    return out


def estimate_ideal(field, x_mm, t_s):
    """Ideal (not available in real time): mean of the 4 RDS points around (x, t): the two
    stations bracketing x at the two bins bracketing t (newest bin <= t and the next one)."""
    x = np.atleast_1d(np.asarray(x_mm, dtype=float))
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    i = field.station_bracket(x)
    j = field.newest_bin(t)
    in_space = i >= 0
    in_time = (j >= 0) & (j + 1 <= field.bin_end_s.size - 1)
    need = in_space & in_time
    i1 = np.where(need, i + 1, -1)
    j1 = np.where(need, j + 1, -1)
    est = _mean_of(field, [i, i1, i, i1], [j, j, j1, j1], need)
    est[~need] = np.nan
    return est, _reasons(est, in_space, in_time)


def estimate_with_latency(field, x_mm, t_s, latency_s):
    """Real time (latency 0) or latency L: mean of the two stations bracketing x at the newest
    bin reported at or before t - L."""
    if latency_s < 0:
        raise RdsInputError("latency must be >= 0 s, got %g" % latency_s)
    x = np.atleast_1d(np.asarray(x_mm, dtype=float))
    t = np.atleast_1d(np.asarray(t_s, dtype=float))
    i = field.station_bracket(x)
    j = field.newest_bin(t - latency_s)
    # Past the end of the file the newest bin is unknown (the file may simply stop).
    j = np.where(t < field.t_end_s + BIN_S, j, -1)
    in_space = i >= 0
    in_time = j >= 0
    need = in_space & in_time
    i1 = np.where(need, i + 1, -1)
    est = _mean_of(field, [i, i1], [j, j], need)
    est[~need] = np.nan
    return est, _reasons(est, in_space, in_time)


# -- loading ------------------------------------------------------------------------------

# Plain decimal numbers as the export writes them ("53.3", "1720436430.0", "-1", "1.5e3");
# float() would also take "nan", "inf", "1_000" and " 5 ", which no export writes.
_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d{1,3})?\Z")
# The range a row's station and time must lie in: I-24 runs MM 0-185 in Tennessee; unix time
# on 32 bits (1970-2106), as the bags' stamps.
MILE_MARKER_RANGE = (0.0, 1000.0)
TIME_RANGE_S = (0.0, 4294967295.0)
# The station x bin grid may hold at most this many cells per data row (at least
# MIN_GRID_CELLS): a row years after the others would otherwise make a grid of billions of
# absent cells. Memory stays bounded by the file's size, not by its time stamps.
MAX_CELLS_PER_ROW = 20
MIN_GRID_CELLS = 1000000
# A line longer than this is not an RDS row (the export's are ~100 characters).
MAX_LINE_CHARS = 4096


def _parse_float(text, what, line_no, path, lo=None, hi=None):
    raw = text.strip() if text is not None else ""
    if not _NUMBER.match(raw):
        raise RdsInputError("%s:%d: %s is not a number: %r" % (path, line_no, what, text[:40]))
    v = float(raw)
    if lo is not None and not (math.isfinite(v) and lo <= v <= hi):
        raise RdsInputError("%s:%d: %s = %s is outside [%.10g, %.10g]" % (path, line_no, what, raw, lo, hi))
    return v


def _rows(path, fh, mm_col, col, n_header):
    """(mm, t, speed, line) per data row; every malformed row is an error naming its line."""
    reader = csv.reader(fh)
    next(reader)  # the header, read by the caller
    while True:
        line_no = reader.line_num + 1
        try:
            fields = next(reader)
        except StopIteration:
            return
        except UnicodeDecodeError as e:
            raise RdsInputError("%s:%d: not text (UTF-8): byte 0x%02x; is this an RDS CSV?"
                                % (path, line_no, e.object[e.start]))
        except csv.Error as e:
            raise RdsInputError("%s:%d: not a CSV row: %s" % (path, line_no, e))
        line_no = reader.line_num  # a quoted field may span lines: the row's last line
        if not fields:
            continue  # a blank line
        if len(fields) != n_header:
            raise RdsInputError("%s:%d: %d fields, the header has %d (a row cut short?)"
                                % (path, line_no, len(fields), n_header))
        yield fields, line_no


def _ends_with_newline(path):
    with open(path, "rb") as fh:
        fh.seek(0, os.SEEK_END)
        if fh.tell() == 0:
            return False
        fh.seek(-1, os.SEEK_END)
        return fh.read(1) in (b"\n", b"\r")


def load_rds(path, lane=1):
    """Reads an RDS CSV in the layout of the ASMx export and returns the SpeedField of one
    lane, with the bad-data rule applied and counted. Raises RdsInputError on bad input."""
    if lane not in LANES:
        raise RdsInputError("--lane must be one of %s, got %r" % (LANES, lane))
    col = "lane%d_speed" % lane
    if os.path.isdir(path):
        raise RdsInputError("RDS file %s is a directory" % path)
    try:
        fh = open(path, newline="", encoding="utf-8", errors="strict")
    except OSError as e:
        raise RdsInputError("cannot read RDS file %s: %s" % (path, e.strerror or e))
    csv.field_size_limit(MAX_LINE_CHARS)
    with fh:
        try:
            header = next(csv.reader(fh), None)
        except UnicodeDecodeError as e:
            raise RdsInputError("%s:1: not text (UTF-8): byte 0x%02x; is this an RDS CSV?"
                                % (path, e.object[e.start]))
        except csv.Error as e:
            raise RdsInputError("%s:1: not a CSV header: %s" % (path, e))
        if not header:
            raise RdsInputError("%s: empty file (expected a CSV header)" % path)
        header = [h.strip() for h in header]
        # `milemarker` is the station to 0.01 mile; TDOT's rounded label only if it is absent
        mm_col = "milemarker" if "milemarker" in header else "tdot_milemarker"
        missing = [c for c in (mm_col, "time_unix_fix", col) if c not in header]
        if missing:
            raise RdsInputError("%s: missing column(s) %s; header is %s"
                                % (path, ", ".join(missing), ",".join(header)[:200]))
        fh.seek(0)
        i_mm, i_t, i_v = header.index(mm_col), header.index("time_unix_fix"), header.index(col)
        mms, ts, vs, lines = [], [], [], []
        for fields, line_no in _rows(path, fh, mm_col, col, len(header)):
            mms.append(_parse_float(fields[i_mm], mm_col, line_no, path, *MILE_MARKER_RANGE))
            ts.append(_parse_float(fields[i_t], "time_unix_fix", line_no, path, *TIME_RANGE_S))
            raw = fields[i_v].strip()
            # blank = no measurement; any number is kept here and judged by the bad-data rule
            vs.append(float("nan") if raw == "" else _parse_float(raw, col, line_no, path))
            lines.append(line_no)
    if not mms:
        raise RdsInputError("%s: no data rows" % path)
    if not _ends_with_newline(path):
        # the export ends every row with a newline: a last row without one was cut short
        raise RdsInputError("%s:%d: the file ends inside this row (cut short?)" % (path, lines[-1]))
    return field_from_rows(mms, ts, vs, lane=lane, source=str(path), line_no=lines)


def _station_dropouts(unusable, whole_gap):
    """Runs of >= DROPOUT_MIN_BINS unusable bins per station: (station index, first bin,
    length, whether the run lies entirely in a whole-corridor gap)."""
    out = []
    n_bins = unusable.shape[1]
    for s in range(unusable.shape[0]):
        b = 0
        while b < n_bins:
            if not unusable[s, b]:
                b += 1
                continue
            e = b
            while e < n_bins and unusable[s, e]:
                e += 1
            if e - b >= DROPOUT_MIN_BINS:
                out.append((s, b, e - b, bool(np.all(whole_gap[b:e]))))
            b = e
    return out


def field_from_rows(mm, t, v, lane=None, source=None, line_no=None):
    """Builds the SpeedField from per-row (station mile marker, bin end time, speed) and
    applies the bad-data rule. Rows off the 30 s grid are refused (the file is not in the
    expected layout), and so are times spread so far apart that the grid would be almost all
    absent bins (its size is bounded by the number of rows). line_no: each row's line in the
    file, for the messages."""
    mm = np.asarray(mm, dtype=float)
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if not (np.isfinite(mm).all() and np.isfinite(t).all()):
        raise RdsInputError("%s: mile markers and times must be finite numbers" % source)
    stations = np.unique(mm)
    t0, t1 = t.min(), t.max()
    n_bins_f = (t1 - t0) / BIN_S + 1.0
    max_cells = max(MAX_CELLS_PER_ROW * t.size, MIN_GRID_CELLS)
    if stations.size * n_bins_f > max_cells:
        # name the row farthest from the median time: the one that spreads the grid
        k = int(np.argmax(np.abs(t - np.median(t))))
        where = ("line %d" % line_no[k]) if line_no is not None else ("row %d" % k)
        raise RdsInputError(
            "%s: %s: time %.0f is %.1f days from the file's median time; %d rows over %d "
            "stations would need %.3g bins of %g s (more than %d grid cells): not one RDS "
            "morning" % (source, where, t[k], abs(t[k] - np.median(t)) / 86400.0, t.size,
                         stations.size, n_bins_f, BIN_S, max_cells))
    off = np.abs((t - t0) / BIN_S - np.round((t - t0) / BIN_S))
    if np.any(off > 1e-6):
        bad = t[off > 1e-6][0]
        raise RdsInputError("%s: time %r is not on the %g s grid of the file (first bin %r)"
                            % (source, bad, BIN_S, t0))
    n_bins = int(round((t1 - t0) / BIN_S)) + 1
    if stations.size < 2 or n_bins < 2:
        raise RdsInputError("%s: needs at least 2 stations and 2 bins, has %d and %d"
                            % (source, stations.size, n_bins))
    bins = t0 + BIN_S * np.arange(n_bins)
    si = np.searchsorted(stations, mm)
    ti = np.round((t - t0) / BIN_S).astype(int)

    blank = ~np.isfinite(v)
    negative = np.isfinite(v) & (v < 0)
    too_fast = np.isfinite(v) & (v > MAX_VALID_SPEED_MPH)
    usable = ~(blank | negative | too_fast)

    grid = np.full((stations.size, n_bins), np.nan)
    seen = np.zeros(grid.shape, dtype=int)
    np.add.at(seen, (si, ti), 1)
    # A (station, bin) reported twice with different usable speeds is contradictory: unusable.
    dup_cells = seen > 1
    first = np.full(grid.shape, np.nan)
    conflict = np.zeros(grid.shape, dtype=bool)
    for k in np.nonzero(usable)[0]:
        a, b = si[k], ti[k]
        if np.isnan(first[a, b]):
            first[a, b] = v[k]
        elif first[a, b] != v[k]:
            conflict[a, b] = True
    # A cell reported once usable and once unusable keeps the usable report.
    grid[:] = first
    grid[conflict] = np.nan

    absent = seen == 0
    whole_gap = np.all(absent, axis=0)
    unusable_cell = ~np.isfinite(grid)
    dropouts = _station_dropouts(unusable_cell, whole_gap)
    quality = {
        "rule": ("unusable: blank, negative or > %g mph speeds and absent bins; 0 mph kept; "
                 "no interpolation; station dropout = >= %d consecutive unusable bins"
                 % (MAX_VALID_SPEED_MPH, DROPOUT_MIN_BINS)),
        "rows": int(v.size),
        "stations": int(stations.size),
        "bins": int(n_bins),
        "grid_cells": int(grid.size),
        "blank_speed": int(blank.sum()),
        "negative_speed": int(negative.sum()),
        "over_100_mph": int(too_fast.sum()),
        "zero_speed_kept": int((usable & (v == 0)).sum()),
        "absent_bins": int(absent.sum()),
        "whole_corridor_gap_bins": int(whole_gap.sum()),
        "duplicate_cells": int(dup_cells.sum()),
        "conflicting_duplicates": int(conflict.sum()),
        "usable_cells": int(np.isfinite(grid).sum()),
        "unusable_cells": int(unusable_cell.sum()),
        "station_dropouts": len(dropouts),
        "station_dropout_bins": int(sum(n for _, _, n, _ in dropouts)),
        "station_dropouts_excluding_whole_gaps": int(sum(
            1 for _, _, _, in_gap in dropouts if not in_gap)),
        "dropout_list": [{"station_mm": float(stations[si_]), "from_bin_end_s": float(bins[b0]),
                          "bins": int(n), "whole_corridor_gap": bool(in_gap)}
                         for si_, b0, n, in_gap in dropouts],
    }
    return SpeedField(stations, bins, grid, quality=quality, lane=lane, source=source)


# -- virtual probes -----------------------------------------------------------------------

def drive_probe(field, t_start_s, from_mm=70.0, to_mm=53.0, step_s=1.0, max_duration_s=None):
    """Drives one virtual westbound probe through the speed field from from_mm towards to_mm.

    The probe moves at the ideal estimate at its point (mean of the 4 RDS points around it).
    Where that is not available because a point is unusable, it moves at the mean of the
    usable ones among the 4; with none usable it holds its last speed (waits at its start
    when it has none yet). The seconds driven on
    such a fallback are returned (it affects only where the probe is, never an estimate).
    It stops at to_mm, at the westernmost station, or when the file ends.
    Returns (t_s array, x_mm array, fallback_s, finished).
    """
    if from_mm <= to_mm:
        raise RdsInputError("westbound probes need --from-mm > --to-mm")
    end_mm = max(to_mm, field.station_mm[0])
    start_mm = min(from_mm, field.station_mm[-1])
    if start_mm <= end_mm:
        raise RdsInputError("the probe range MM %g-%g does not overlap the stations MM %g-%g"
                            % (from_mm, to_mm, field.station_mm[0], field.station_mm[-1]))
    t_stop = field.t_end_s if max_duration_s is None else min(field.t_end_s,
                                                                t_start_s + max_duration_s)
    ts, xs = [], []
    x, t = start_mm, float(t_start_s)
    v_last = None
    fallback_s = 0.0
    S = field.station_mm
    grid = field.speed_mph
    n_bins = field.bin_end_s.size
    while t <= t_stop:
        ts.append(t)
        xs.append(x)
        if x <= end_mm:
            return np.array(ts), np.array(xs), fallback_s, True
        i = int(np.searchsorted(S, x, side="right") - 1)
        i = min(max(i, 0), S.size - 2)
        j = int(math.floor((t - field.t0_s) / BIN_S + 1e-9))
        j = min(max(j, 0), n_bins - 2)
        pts = (grid[i, j], grid[i + 1, j], grid[i, j + 1], grid[i + 1, j + 1])
        good = [p for p in pts if math.isfinite(p)]
        if len(good) == 4:
            v = sum(good) / 4.0
        else:
            fallback_s += step_s
            v = sum(good) / len(good) if good else (v_last if v_last is not None else 0.0)
        v_last = v
        x = max(end_mm, x - v * step_s / 3600.0)
        t += step_s
    return np.array(ts), np.array(xs), fallback_s, False


def probe_start_times(field, every_s=120.0):
    """One probe every `every_s` from the first bin of the morning; the last start leaves a
    probe at least one bin to drive."""
    return np.arange(field.t0_s, field.t_end_s - BIN_S, every_s)


# -- statistics ---------------------------------------------------------------------------

def error_stats(err_mph):
    """std, mean (signed), mean |e|, p95 |e| and n of an error sample (mph)."""
    e = np.asarray(err_mph, dtype=float)
    e = e[np.isfinite(e)]
    if e.size == 0:
        return {"n": 0, "std_mph": None, "mean_mph": None, "mean_abs_mph": None,
                "p95_abs_mph": None}
    return {
        "n": int(e.size),
        "std_mph": float(np.std(e)),
        "mean_mph": float(np.mean(e)),
        "mean_abs_mph": float(np.mean(np.abs(e))),
        "p95_abs_mph": float(np.percentile(np.abs(e), 95)),
    }


def analyse(field, t_s, x_mm, latencies_s, traj_id=None):
    """Estimates along the given trajectory points and their errors against the ideal.

    Statistics are over the common set of points where the ideal and every requested latency
    have an estimate, so that the latencies are compared on the same points (a latency that
    has no estimate at any point is left out of that set and reported with n = 0). Returns a dict
    with per-point arrays (ideal, estimates, errors, common mask), per-latency stats and
    exclusion counts by reason.
    """
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(x_mm, dtype=float)
    ideal, ideal_why = estimate_ideal(field, x, t)
    est = {}
    why = {}
    for L in latencies_s:
        est[L], why[L] = estimate_with_latency(field, x, t, L)
    # A latency with no estimate anywhere (a drive shorter than the latency, at the start of
    # the file) is reported with n = 0 instead of emptying the common set of the others.
    common = np.isfinite(ideal)
    for L in latencies_s:
        if np.any(np.isfinite(ideal) & np.isfinite(est[L])):
            common &= np.isfinite(est[L])
    stats = {}
    for L in latencies_s:
        s = error_stats(est[L][common] - ideal[common])
        own = np.isfinite(ideal) & np.isfinite(est[L])
        s["n_own"] = int(own.sum())
        s["std_mph_own"] = error_stats(est[L][own] - ideal[own])["std_mph"]
        stats[L] = s

    def count(reasons):
        out = {}
        for r in reasons[reasons != ""]:
            out[r] = out.get(r, 0) + 1
        return out

    excluded = {"ideal": count(ideal_why)}
    for L in latencies_s:
        excluded["latency_%gs" % L] = count(why[L])
    return {
        "t_s": t, "x_mm": x, "traj_id": traj_id, "ideal": ideal, "estimates": est,
        "common": common, "stats": stats, "excluded": excluded,
        "points": int(t.size), "points_scored": int(common.sum()),
    }


def latency_label(latency_s):
    """0 -> 'real time', 120 -> '2 min latency', 45 -> '45 s latency'."""
    if latency_s == 0:
        return "real time"
    if latency_s % 60 == 0:
        return "%d min latency" % (latency_s // 60)
    return "%g s latency" % latency_s


def parse_latencies(text):
    """'0,60,120,300' -> [0.0, 60.0, 120.0, 300.0] (seconds, unique, ascending)."""
    try:
        vals = [float(p) for p in text.split(",") if p.strip() != ""]
    except ValueError:
        raise RdsInputError("--latency takes seconds separated by commas, e.g. 0,60,120,300; "
                            "got %r" % text)
    if not vals or any((not math.isfinite(v)) or v < 0 for v in vals):
        raise RdsInputError("--latency needs one or more latencies >= 0 s, got %r" % text)
    for v in vals:
        if v > MAX_LATENCY_S:
            raise RdsInputError("--latency %g s: must be in [0, %g] s (data older than that "
                                "says nothing about the road now)" % (v, MAX_LATENCY_S))
    if len(set(vals)) > MAX_LATENCIES:
        raise RdsInputError("--latency: at most %d latencies, got %d" % (MAX_LATENCIES, len(set(vals))))
    return sorted(set(vals))
