"""The tests' own conversion of the corridor's local time (CDT) to a unix stamp, written out
here rather than taken from core/args.py, whose window it checks."""
import datetime

from middleway_sumo.core import corridor as C


def unix(day, hh, mi):
    d = datetime.datetime.strptime(day, "%Y-%m-%d").replace(hour=hh, minute=mi)
    return (d - datetime.datetime(1970, 1, 1)).total_seconds() - C.CDT_OFFSET_S
