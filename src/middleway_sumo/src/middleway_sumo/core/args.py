"""The checks that the package's tools (study, collisions, station_fit, benchmark) make of the
arguments they share: the RDS file, the window in the corridor's local time, the corridor's
span and the penetration. Each raises BadArgument with one line naming the flag, which the
tool prints with fail()."""
import datetime
import math
import os
import sys

from middleway_sumo.core import corridor as C
from middleway_sumo.core.simulation import valid_time_to_teleport


class BadArgument(ValueError):
    """One line: the flag and what is wrong with its value."""


def fail(prog, msg):
    """A tool's refusal: one line "prog: msg" on stderr and exit 2, argparse's code for bad usage
    (nothing has been simulated or written at that point)."""
    sys.stderr.write("%s: %s\n" % (prog, msg))
    sys.exit(2)


def rds(path, prog):
    """The RDS file at path, loaded (corridor.Rds); one line on stdout says what was read and
    what was skipped as unusable."""
    if not os.path.isfile(path):
        raise BadArgument("--rds %s: no such file" % path)
    try:
        data = C.load_rds(path)
    except C.DataError as e:
        raise BadArgument("--rds: %s" % e)
    print("%s: %s: %s, %d stations in MM %.1f-%.1f, %d bins; skipped %d unusable lane values, %d bad rows" % (
        prog, path, data.day, len(data.stations_mm), C.MM_END, C.MM_START, len(data.times_unix),
        data.skipped["bad_lane_speed"], data.skipped["bad_row"]), flush=True)
    return data


def time_to_teleport(s):
    """SUMO's time-to-teleport: a finite number of seconds > 0, or -1 (never teleport)."""
    if not valid_time_to_teleport(s):
        raise BadArgument("--time-to-teleport %g: must be -1 (never) or finite and > 0 s" % s)
    return s


def window(data, start=None, duration_s=None):
    """(t0_unix, duration_s) of the window from local time `start` ("HH:MM" or "HH:MM:SS"; None:
    the file's first bin, which the seconds can name, e.g. 06:00:30) lasting duration_s (None: to
    the file's last bin), inside the file's span."""
    first, last = data.times_unix[0], data.times_unix[-1]
    t0 = first
    if start is not None:
        try:
            parts = [int(x) for x in start.split(":")]
            if len(parts) not in (2, 3):
                raise ValueError(start)
            hh, mm, ss = parts + [0] * (3 - len(parts))
            day = datetime.datetime.utcfromtimestamp(first + C.CDT_OFFSET_S).replace(hour=hh, minute=mm, second=ss)
        except ValueError:
            raise BadArgument("--start %r: expected HH:MM or HH:MM:SS" % start)
        t0 = (day - datetime.datetime(1970, 1, 1)).total_seconds() - C.CDT_OFFSET_S
        if not (first <= t0 < last):
            raise BadArgument("--start %s outside the file's time span (%s)" % (start, _span_text(first, last)))
    if duration_s is None:
        duration_s = last - t0
    elif not (math.isfinite(duration_s) and duration_s > 0):
        raise BadArgument("--duration %g: must be finite and > 0 s" % duration_s)
    if t0 + duration_s > last + 1:
        raise BadArgument("--duration %g: the window ends after the file's last bin (%s)" % (
            duration_s, _span_text(first, last)))
    return t0, duration_s


def span(mm_hi=None, mm_lo=None):
    """(mm_hi, mm_lo) of the simulated road, None meaning the corridor's end."""
    hi = C.MM_START if mm_hi is None else mm_hi
    lo = C.MM_END if mm_lo is None else mm_lo
    if not (C.MM_END <= lo < hi <= C.MM_START):   # also false for NaN
        raise BadArgument("--mm-hi/--mm-lo %g/%g: need %.1f <= lo < hi <= %.1f" % (hi, lo, C.MM_END, C.MM_START))
    return hi, lo


def penetration(p):
    if not (0.0 <= p <= 1.0):                       # also false for NaN
        raise BadArgument("--penetration %g outside [0, 1]" % p)
    return p


def _span_text(first, last):
    local = lambda t: datetime.datetime.utcfromtimestamp(t + C.CDT_OFFSET_S).strftime("%H:%M:%S")
    return "%s-%s local" % (local(first), local(last))


def fresh_outputs(out_dir, names, force=False):
    """Refuses to run when one of the files the tool writes into out_dir is there already
    (a user's earlier result), unless force; the tools write them only at the end, so a run
    that fails leaves the earlier ones as they were."""
    there = [n for n in names if os.path.exists(os.path.join(out_dir, n))]
    if there and not force:
        raise BadArgument("--out %s: %s exists (add --force to replace it)" % (out_dir, ", ".join(there)))
