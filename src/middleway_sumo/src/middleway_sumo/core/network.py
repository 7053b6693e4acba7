"""Writes the SUMO network (plain XML -> netconvert), the demand and the detectors/gantry
signs of a corridor window. Everything from the corridor module's tables and rules."""
import bisect
import dataclasses
import math
import os
import subprocess
import xml.etree.ElementTree as ET
from xml.sax.saxutils import quoteattr

from . import corridor as C
from .env import sumo_binary

RAMP_LENGTH_M = 300.0
ACCEL_LANE_M = 500.0   # chosen by the speed field's RMSE among 250 and 500 m (README)
LANE_SPEED_MPS = 70 * C.MPS_PER_MPH   # the corridor's unrestricted limit (70 mph)
RAMP_SPEED_MPS = 20.0
# vType ids: the controlled vehicles' (the C++ run and the collision classes tell them by it)
# and the human drivers' of the main line and of the on-ramps
CONTROLLED_VTYPE_ID = "middleway_d"
HUMAN_VTYPE_ID = "human_d"
HUMAN_RAMP_VTYPE_ID = "human_ramp_d"
CONTROLLED_SPEED_FACTOR = 1.0         # SUMO's own speed limit for the controlled vType; their laws set v
MIN_INITIAL_SPACING_M = 10.0   # no initial vehicle closer than this to the one ahead (4.8 m long)
# A human driver decides (accelerates, changes lanes) every HUMAN_ACTION_STEP_S, a reaction
# interval; positions still advance every simulation step. SUMO's own decision logic is most of
# its step cost: 0.5 s instead of every 0.1 s step makes SUMO alone 2.4x faster on the whole
# corridor (README). The controlled vehicles keep SUMO's default, the step: their pipeline runs at 10 Hz.
HUMAN_ACTION_STEP_S = 0.5
# The initial state's safety rule: no vehicle starts faster than it can stop behind the one
# ahead when both brake at INITIAL_BRAKE_MPS2, the weakest brake on the road (the controlled
# vehicles' ACC limit).
INITIAL_BRAKE_MPS2 = 3.5


def initial_safe_speed_mps(gap_m, v_ahead_mps, brake_mps2=INITIAL_BRAKE_MPS2):
    """The highest speed v from which a vehicle gap_m behind one at v_ahead_mps stops behind it
    when both brake at brake_mps2: v^2 / (2 b) = gap_m + v_ahead^2 / (2 b). Never binds below the
    speed ahead: it only slows a vehicle that starts faster than the one in front of it."""
    return math.sqrt(v_ahead_mps * v_ahead_mps + 2.0 * brake_mps2 * max(0.0, gap_m))


def _attrs(**kw):
    return " ".join("%s=%s" % (k, quoteattr(str(v))) for k, v in kw.items())


class Network:
    """A window [mm_lo, mm_hi] of the corridor over [t0, t1) (unix s)."""

    def __init__(self, rds, gantry_table, mm_hi, mm_lo, t0, t1, human=None, initial_state=True, controlled_vtype=None,
                 human_params=None):
        """controlled_vtype: further attributes of the controlled vehicles' vType (their driver's
        lane changes, simulation.DRIVER_PARAMS); None: SUMO's defaults. human_params: HumanDriver
        fields replaced after the fit (simulation.HUMAN_PARAMS)."""
        self.rds, self.mm_hi, self.mm_lo, self.t0, self.t1 = rds, mm_hi, mm_lo, t0, t1
        self.gantry_table = gantry_table
        self.stations = [mm for mm in rds.stations_mm if mm_lo <= mm <= mm_hi]
        if len(self.stations) < 2:
            raise C.DataError("fewer than 2 RDS stations between MM %.2f and %.2f" % (mm_lo, mm_hi))
        # human drivers: the IDM's common values, a capacity drop at the queue head fitted to its discharge
        self.queue_head = C.queue_head(rds, t0, t1, self.stations)   # (mm upstream, mm downstream) or None
        self.head_capacity_veh_s = C.head_discharge_veh_s(rds, t0, t1, self.stations)   # per interval
        self.human = human if human is not None else C.human_driver(self.head_capacity_veh_s)
        if human_params:
            self.human = dataclasses.replace(self.human, **human_params)
        self.initial_state = initial_state
        self.controlled_vtype = dict(controlled_vtype or {})
        self.ramps, self.station_flows = C.derive_ramps(rds, t0, t1, self.stations)
        self.x0 = C.mm_to_x(mm_hi)

    def x(self, mm):
        return C.mm_to_x(mm) - self.x0

    def write(self, out_dir, penetration, controlled_first=False):
        os.makedirs(out_dir, exist_ok=True)
        nodes, edges = [], []
        # main-line points in the direction of travel: start, stations, ramps, end
        points = [("start", self.mm_hi)] + [("st%.2f" % mm, mm) for mm in sorted(self.stations, reverse=True)
                                             if self.mm_lo < mm < self.mm_hi]
        points += [("%s%.3f" % (r.kind, r.mm), r.mm) for r in self.ramps] + [("end", self.mm_lo)]
        points.sort(key=lambda p: -p[1])
        self.main_edges = []
        self.station_edge = {}
        self.edge_x = {}   # main edge -> (x start, x end, first main lane)
        self.exit_edge = {}   # main edge ending at an off-ramp -> that off-ramp's edge id
        self.exit_mm = {}     # ... -> that off-ramp's mile marker
        self.onto_edge = {}   # on-ramp's edge id -> the main edge it merges onto
        prev, prev_x = None, None
        k = 0
        for j, (name, mm) in enumerate(points):
            x = self.x(mm)
            nodes.append('<node %s/>' % _attrs(id=name, x="%.2f" % x, y=0, type="priority"))
            if name.startswith("on"):
                # acceleration lane: 5 lanes for ACCEL_LANE_M after the merge (or 60 % of the way
                # to the next point when that is closer)
                acc_m = min(ACCEL_LANE_M, 0.6 * (self.x(points[j + 1][1]) - x))
                nodes.append('<node %s/>' % _attrs(id=name + "_acc", x="%.2f" % (x + acc_m), y=0,
                                                   type="priority"))
                nodes.append('<node %s/>' % _attrs(id=name + "_src", x="%.2f" % (x - RAMP_LENGTH_M), y=-60))
            if name.startswith("off"):
                nodes.append('<node %s/>' % _attrs(id=name + "_dst", x="%.2f" % (x + RAMP_LENGTH_M), y=-60))
            if prev is not None:
                eid = "m%d" % k
                k += 1
                edges.append('<edge %s/>' % _attrs(id=eid, **{"from": prev}, to=name, numLanes=C.LANES,
                                                   speed="%.3f" % LANE_SPEED_MPS))
                self.main_edges.append(eid)
                self.edge_x[eid] = (prev_x, x, 0)
                if name.startswith("off"):
                    self.exit_edge[eid] = name
                    self.exit_mm[eid] = mm
                if prev.startswith("st") or prev == "start":
                    self.station_edge[float(prev[2:]) if prev != "start" else self.mm_hi] = eid
            if name.startswith("on"):
                edges.append('<edge %s/>' % _attrs(id=name, **{"from": name + "_src"}, to=name, numLanes=1,
                                                   speed=RAMP_SPEED_MPS))
                eid = "m%d" % k
                k += 1
                edges.append('<edge %s/>' % _attrs(id=eid, **{"from": name}, to=name + "_acc", numLanes=C.LANES + 1,
                                                   speed="%.3f" % LANE_SPEED_MPS))
                self.main_edges.append(eid)
                self.onto_edge[name] = eid
                self.edge_x[eid] = (x, x + acc_m, 1)   # lane 0 is the acceleration lane
                prev, prev_x = name + "_acc", x + acc_m
                continue
            if name.startswith("off"):
                edges.append('<edge %s/>' % _attrs(id=name, **{"from": name}, to=name + "_dst", numLanes=1,
                                                   speed=RAMP_SPEED_MPS))
            prev, prev_x = name, x
        # the queue head's main edges (between its two stations): the capacity drop's
        self.head_edges = []
        if self.queue_head is not None:
            xa, xb = self.x(self.queue_head[0]), self.x(self.queue_head[1])
            self.head_edges = [e for e in self.main_edges if xa - 0.01 <= self.edge_x[e][0] and self.edge_x[e][1] <= xb + 0.01]
        # stations exactly at a ramp node have no edge of their own: the next main edge
        for mm in self.stations:
            if mm not in self.station_edge:
                self.station_edge[mm] = None
        nod, edg, net = (os.path.join(out_dir, f) for f in ("corridor.nod.xml", "corridor.edg.xml", "corridor.net.xml"))
        with open(nod, "w") as f:
            f.write("<nodes>\n  " + "\n  ".join(nodes) + "\n</nodes>\n")
        with open(edg, "w") as f:
            f.write("<edges>\n  " + "\n  ".join(edges) + "\n</edges>\n")
        r = subprocess.run([sumo_binary("netconvert"), "-n", nod, "-e", edg, "-o", net, "--no-turnarounds", "true",
                            "--offset.disable-normalization", "true", "--no-warnings", "true"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("netconvert failed: " + r.stderr.strip()[-500:])
        self.net_file = net
        self.lane_length_m = {ln.get("id"): float(ln.get("length")) for ln in ET.parse(net).getroot().iter("lane")}
        self.routes_file = self._write_demand(out_dir, penetration)
        self.add_file = self._write_additional(out_dir)
        return self

    def route_edges(self, origin, destination):
        """The edges from origin (a main edge or an on-ramp) to destination (an off-ramp or the
        last main edge). The corridor has one path between them; the demand names it, so SUMO
        gives its vehicles no routing device (a trip's from/to would: 5 % of SUMO's instructions
        on the whole corridor, README "Cost", for a route it cannot choose)."""
        edges = [origin] if origin in self.onto_edge else []
        first = self.onto_edge.get(origin, origin)
        for e in self.main_edges[self.main_edges.index(first):]:
            edges.append(e)
            if e == destination:
                return edges
            if self.exit_edge.get(e) == destination:
                return edges + [destination]
        raise ValueError("no path from %s to %s" % (origin, destination))

    def _route_id(self, origin, destination):
        return self._routes.setdefault((origin, destination), "r_%s_%s" % (origin, destination))

    def _destinations(self, from_mm):
        """(destination edge, share) of a vehicle entering the main line at from_mm: each
        off-ramp downstream takes its share of what is left, the rest leaves at the end."""
        dests, survive = [], 1.0
        for r in sorted([r for r in self.ramps if r.kind == "off"], key=lambda r: -r.mm):
            if r.mm < from_mm:
                dests.append(("off%.3f" % r.mm, survive * r.share))
                survive *= 1.0 - r.share
        dests.append((self.main_edges[-1], survive))
        return dests

    def _vtypes(self, penetration):
        """Two human drivers, the same but for lcAssertive (HumanDriver): those entering from
        an on-ramp ("mix_ramp") and those on the main line ("mix"); and the controlled vehicles,
        the share penetration of either."""
        h = self.human

        def human(vid, lc_assertive):
            return '<vType %s/>' % _attrs(id=vid, vClass="passenger", carFollowModel="IDM", accel=h.accel_mps2,
                                          decel=h.decel_mps2, emergencyDecel="9.0", tau="%.3f" % h.tau_s,
                                          minGap="%.2f" % h.min_gap_m, length=h.length_m, delta="%.3f" % h.delta,
                                          lcAssertive=lc_assertive, lcSpeedGain=h.lc_speed_gain,
                                          actionStepLength=HUMAN_ACTION_STEP_S, speedFactor=h.speed_factor,
                                          color="0.7,0.7,0.7")
        share = "%.6f %.6f" % (1.0 - penetration, penetration)
        return [human(HUMAN_VTYPE_ID, h.lc_assertive), human(HUMAN_RAMP_VTYPE_ID, h.ramp_lc_assertive),
                '<vType id="%s" vClass="passenger" length="4.6" minGap="2.5" accel="2.0" decel="3.5" '
                'emergencyDecel="9.0" speedFactor="%g" color="0.6,0.2,0.8"%s/>' % (
                    CONTROLLED_VTYPE_ID, CONTROLLED_SPEED_FACTOR,
                    "".join(" %s=%s" % (k, quoteattr("%g" % v)) for k, v in sorted(self.controlled_vtype.items()))),
                '<vTypeDistribution %s/>' % _attrs(id="mix", vTypes="%s %s" % (HUMAN_VTYPE_ID, CONTROLLED_VTYPE_ID),
                                                   probabilities=share),
                '<vTypeDistribution %s/>' % _attrs(id="mix_ramp", vTypes="%s %s" % (HUMAN_RAMP_VTYPE_ID,
                                                                                      CONTROLLED_VTYPE_ID),
                                                   probabilities=share)]

    def _initial_vehicles(self):
        """The road at the window's start as the stations measured it (corridor.initial_state):
        per main lane, vehicles evenly spaced at the measured density of the nearest station
        and at its measured speed, then each slowed where needed so that it can stop behind the
        vehicle ahead of it (initial_safe_speed_mps: a free-flowing stretch can end at a queue).
        Destinations by the off-ramp shares, assigned in turn (deterministic); a vehicle on the
        edge before an off-ramp takes that exit only from the lane that leads onto it (lane 0,
        with the exit's share of all four lanes): from another lane it could not reach it, and
        SUMO stops it dead at the lane's end."""
        state = C.initial_state(self.rds, self.t0, self.stations)
        st_x = sorted((self.x(mm), mm) for mm in self.stations)
        # each station holds the stretch nearer to it than to its neighbours
        bounds = [0.5 * (a[0] + b[0]) for a, b in zip(st_x, st_x[1:])]
        lowest_desired_mps = min(self.human.speed_factor_min, CONTROLLED_SPEED_FACTOR) * LANE_SPEED_MPS
        placed = []   # (main lane index, x, edge index, edge, lane, pos, measured speed, free flow)
        for k, eid in enumerate(self.main_edges):
            xa, xb, lane0 = self.edge_x[eid]
            lanes = [lane0 + i for i in range(C.LANES)]
            length = min(self.lane_length_m.get("%s_%d" % (eid, ln), xb - xa) for ln in lanes)
            for i, ln in enumerate(lanes):
                pos = None   # None: before the lane's first vehicle, placed at a staggered offset
                while pos is None or pos < length - 5.0:
                    j = bisect.bisect_right(bounds, xa + (pos or 0.0))
                    k_per_m, v_mps = state[st_x[j][1]]
                    if k_per_m <= 0.0:   # an empty stretch: go on at the next station's
                        if j == len(bounds):
                            break
                        pos = bounds[j] - xa + 1e-6
                        continue
                    spacing = max(1.0 / k_per_m, MIN_INITIAL_SPACING_M)
                    if pos is None:
                        pos = spacing * (0.5 + i / float(C.LANES))   # lanes staggered
                        continue
                    placed.append((i, xa + pos, k, eid, ln, pos, v_mps, v_mps >= lowest_desired_mps))
                    pos += spacing
        # slow each vehicle to what it can stop from behind the one ahead, downstream first
        # (measured speeds; a free-flowing vehicle that need not slow keeps its desired speed)
        speed = [p[6] for p in placed]
        ahead = {}   # main lane -> (x, speed) of the vehicle placed just downstream
        for j in sorted(range(len(placed)), key=lambda j: -placed[j][1]):
            lane, x = placed[j][0], placed[j][1]
            if lane in ahead:
                speed[j] = min(speed[j], initial_safe_speed_mps(ahead[lane][0] - x - self.human.length_m, ahead[lane][1]))
            ahead[lane] = (x, speed[j])
        out = []
        for n, j in enumerate(sorted(range(len(placed)), key=lambda j: (placed[j][2], placed[j][4], placed[j][5]))):
            _, _, k, eid, ln, pos, v_meas, free = placed[j]
            dests = self._destinations(C.x_to_mm(self.x0 + self.edge_x[eid][0]))
            if eid in self.exit_mm:
                # the edge's own exit only from lane 0, which takes the exit's share of all four
                # lanes (up to all of lane 0), so as many vehicles leave there as the share says
                own = min(1.0, C.LANES * dict(dests)[self.exit_edge[eid]]) if ln == 0 else 0.0
                past = self._destinations(self.exit_mm[eid])   # the off-ramps past this edge's own
                dests = [(self.exit_edge[eid], own)] + [(d, (1.0 - own) * sh) for d, sh in past]
            frac = ((n * 0.618034) % 1.0)   # golden-ratio sequence over the shares
            acc, did = 0.0, dests[-1][0]
            for d, share in dests:
                acc += share
                if frac < acc:
                    did = d
                    break
            # SUMO refuses a depart speed above the vehicle's own desired speed (lane speed x
            # its drawn speed factor): where the measured speed could exceed that (free flow) a
            # vehicle starts at its desired speed, in congestion or behind a slower one at the
            # measured or safe speed (below every desired speed; rounded down, never above it).
            v = speed[j]
            depart_speed = ("desired" if free and v >= v_meas
                            else "%.2f" % (math.floor(100.0 * min(v, lowest_desired_mps)) / 100.0))
            # insertionChecks none: placed exactly as measured (SUMO would otherwise hold back
            # the vehicles closer than its own model's safe gap and insert them later).
            out.append('<vehicle %s/>' % _attrs(id="i_%d_%s_%d" % (k, did, n), type="mix", depart="0.00",
                                                route=self._route_id(eid, did), departPos="%.1f" % pos,
                                                departLane=ln, departSpeed=depart_speed, insertionChecks="none"))
        return out

    def _write_demand(self, out_dir, penetration):
        """The vehicles on the road at the start, then flows per origin and destination and
        5 min interval (corridor module's ramp rule). The main-line inflow enters at the top
        station's measured speed of the interval when that is congested (corridor.boundary_speeds).
        Each (origin, destination) is one named route (route_edges)."""
        self._routes = {}   # (origin, destination) -> route id
        top = max(self.stations)
        origins = [("m0", self.mm_hi + 1.0, self.station_flows[top])]
        origins += [(r.kind + "%.3f" % r.mm, r.mm, r.flows_veh_h) for r in self.ramps if r.kind == "on"]
        top_speed = C.boundary_speeds(self.rds, top, self.t0, self.t1)
        flows = []
        # Each stream (origin, destination) gets whole vehicles per interval by cumulative
        # rounding of its expected count, spaced evenly over the interval (SUMO's "number"): its
        # count through any interval is within half a vehicle of the data's. SUMO's vehsPerHour
        # inserts one at the interval's start and then one per period, half a vehicle too many
        # per flow on average: 2-15 % more than the data per on-ramp (the first 10 min).
        expected = {}   # stream -> (expected vehicles so far, vehicles written so far)
        for oid, omm, q in origins:
            dests = self._destinations(omm)
            for i, qi in enumerate(q):
                b = i * C.DEMAND_INTERVAL_S
                e = min((i + 1) * C.DEMAND_INTERVAL_S, self.t1 - self.t0)
                if e <= b:
                    continue
                # The main line: at the top station's measured speed when it is congested, else
                # at each vehicle's desired speed, on a random lane. Not "max" (as fast as is
                # safe): with vehicles waiting, each went in at the first safe moment, slowly and
                # right behind the last, and the top station read 16 mph against the real 72
                # (README, "Insertion"). The ramps' vehicles start on their own ramp: "max".
                lane, speed = "best", "max"
                if oid == "m0":
                    lane = "random"
                    speed = "%.2f" % top_speed[i] if top_speed[i] is not None else "desired"
                for did, share in dests:
                    so_far, written = expected.get((oid, did), (0.0, 0))
                    so_far += qi * share * (e - b) / 3600.0
                    n = int(math.floor(so_far + 0.5)) - written
                    expected[(oid, did)] = (so_far, written + n)
                    if n > 0:
                        flows.append((b, '<flow %s/>' % _attrs(id="f_%s_%s_%d" % (oid, did, i),
                                                               type="mix" if oid == "m0" else "mix_ramp", begin=b,
                                                               end=e, route=self._route_id(oid, did), number=n,
                                                               departLane=lane, departSpeed=speed)))
        flows.sort(key=lambda f: f[0])
        init = self._initial_vehicles() if self.initial_state else []
        routes = ['<route %s/>' % _attrs(id=rid, edges=" ".join(self.route_edges(o, d)))
                  for (o, d), rid in sorted(self._routes.items())]
        path = os.path.join(out_dir, "corridor.rou.xml")
        with open(path, "w") as f:
            f.write("<routes>\n  " + "\n  ".join(self._vtypes(penetration) + routes + init + [x for _, x in flows])
                    + "\n</routes>\n")
        return path

    def _write_additional(self, out_dir):
        path = os.path.join(out_dir, "corridor.add.xml")
        with open(path, "w") as f:
            f.write("<additional>\n")
            for g, mm in self.gantries():
                f.write('  <poi %s/>\n' % _attrs(id="gantry%d" % g, x="%.2f" % self.x(mm), y=12, type="VSL",
                                                  color="0,1,0", layer=10))
            f.write("</additional>\n")
        return path

    def gantries(self):
        return [(g, mm) for g, mm in self.gantry_table if self.mm_lo <= mm <= self.mm_hi]
