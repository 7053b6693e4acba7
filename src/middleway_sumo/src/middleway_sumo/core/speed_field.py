"""The simulated speed field against the real RDS speeds, per station and 30 s bin.

Simulated station speed (simulation.run with record_stations): the mean speed of the vehicles
on the main line within STATION_HALF_WIDTH_M of the station, sampled at 1 Hz, per 30 s bin
from the window's start; bin b is compared with the RDS bin that ends at t0 + 30 (b + 1).
The first WARMUP_BINS bins (5 min) are left out: the road starts from the stations' first
bin (network._initial_vehicles) and settles into the model's own equilibrium."""
import math
from dataclasses import dataclass

from . import corridor as C

BIN_S = 30.0
WARMUP_BINS = 10


@dataclass
class StationError:
    mm: float
    rmse_mph: float
    bins: int
    real_mean_mph: float
    sim_mean_mph: float


def station_errors(rds, sim_mps, t0, duration_s, stations=None, warmup_bins=WARMUP_BINS):
    """Per station (in the direction of travel) the RMSE of the simulated against the real
    speed over the bins both have, and the overall RMSE over all those bins."""
    nb = int(duration_s // BIN_S)
    if stations is None:
        stations = sorted({k[0] for k in sim_mps})
    per, allsq = [], []
    for mm in sorted(stations, reverse=True):
        sq, rs, ss = [], [], []
        for b in range(warmup_bins, nb):
            real = rds.speed_mph.get((mm, t0 + (b + 1) * BIN_S))
            s = sim_mps.get((mm, b))
            if real is None or s is None:
                continue
            s_mph = s / C.MPS_PER_MPH
            sq.append((s_mph - real) ** 2)
            rs.append(real)
            ss.append(s_mph)
        if sq:
            per.append(StationError(mm, math.sqrt(sum(sq) / len(sq)), len(sq), sum(rs) / len(rs), sum(ss) / len(ss)))
            allsq += sq
    total = math.sqrt(sum(allsq) / len(allsq)) if allsq else float("nan")
    return per, total


def fields_mph(rds, sim_mps, t0, duration_s, stations):
    """(real, simulated) speed in mph as lists of rows (stations ascending), one column per bin;
    None where a bin has no value."""
    nb = int(duration_s // BIN_S)
    real, simm = [], []
    for mm in sorted(stations):
        real.append([rds.speed_mph.get((mm, t0 + (b + 1) * BIN_S)) for b in range(nb)])
        simm.append([sim_mps[(mm, b)] / C.MPS_PER_MPH if (mm, b) in sim_mps else None for b in range(nb)])
    return real, simm
