"""The road's initial state (network._initial_vehicles) on the whole corridor, MM 70.1 -> 53.3,
at 2024-07-08 06:30, where the morning's queues start right behind free-flowing stretches.
Expectations from outside the code under test:
- the safe-speed rule by hand: a vehicle 28.8 m behind one at 5.1 m/s, both braking at the
  ACC's 3.5 m/s^2, stops behind it from v with v^2 / 7 = 28.8 + 5.1^2 / 7, v = sqrt(26.01 +
  201.6) = 15.087 m/s; right behind it (gap 0), from the speed ahead;
- read back from the written route and network files: no initial vehicle starts faster than
  it can stop behind the one ahead of it in its lane (a vehicle that starts at its desired
  speed counted at the lowest desired speed there is);
- at p = 1 the whole corridor's first 10 s run without a collision. Before the rule, a
  controlled vehicle placed behind the tail of a queue hit it at t = 3.1 s (README,
  "Collisions"), and a vehicle placed near the end of the edge before its off-ramp, in a lane
  that does not lead onto it, stopped dead at the lane's end and was hit at t = 2.7 s.
- a vehicle that starts on the edge before its off-ramp starts in a lane leading onto it
  (the network file's connections);
- each route the demand names is the one SUMO's own router (duarouter) finds between its
  first and last edge;
- the main-line inflow gets onto the road as the top station measured it: in the file's
  first 10 min (free flow at MM 70.09) SUMO inserts nearly as many vehicles at the top as the
  station counted, without long waits, and at about the speed the station measured; the
  drivers from the on-ramps and from the main line have the lane-change parameters of the
  README's model section, and SUMO draws the controlled vehicles' share p of the main line's
  vehicles (on the ramps the controlled ones get in before waiting humans);
- with the variant human/merged_lc_assertive = 1, a human driver from an on-ramp is assertive
  only while merging: on its ramp and on the acceleration lane (lane 0 of a 5-lane main edge,
  read from SUMO's network) its lane-change model's lcAssertive (read back from SUMO) is 3,
  on any main-line lane 1; it keeps its vType (where it came from) and the speed factor SUMO
  drew for it."""
import math
import os
import subprocess
import tempfile
import unittest
import xml.etree.ElementTree as ET

from middleway_sumo.core import env

env.setup()
from middleway_sumo.core import corridor as C  # noqa: E402
from middleway_sumo.core import network as N  # noqa: E402
from middleway_sumo.core.simulation import RunConfig, run, sumo_command  # noqa: E402

from middleway_sumo.ros import paths  # noqa: E402
from local_time import unix  # noqa: E402
from middleway_sumo.core.env import sumo_binary  # noqa: E402


def demand(routes_file, tag):
    """The elements tag ("vehicle", "flow") of a written demand file, each as (attributes,
    origin edge, destination edge) of the named route it takes."""
    root = ET.parse(routes_file).getroot()
    edges = {r.get("id"): r.get("edges").split() for r in root.iter("route")}
    return [(el.attrib, edges[el.get("route")][0], edges[el.get("route")][-1]) for el in root.iter(tag)]

MM_HI, MM_LO = 70.1, 53.3
PENETRATION = 0.1
RAMP_LC_ASSERTIVE, MAIN_LC_ASSERTIVE = 3.0, 1.0   # the README's model section
MERGED_LC_ASSERTIVE = 1.0                          # the variant RampDriversMerge runs
BRAKE_MPS2 = 3.5   # the controlled vType's decel (network._vtypes), the weakest brake on the road


class SafeSpeed(unittest.TestCase):
    def test_by_hand(self):
        self.assertAlmostEqual(N.initial_safe_speed_mps(28.8, 5.1), 15.087, places=3)
        self.assertAlmostEqual(N.initial_safe_speed_mps(0.0, 5.1), 5.1, places=12)
        self.assertAlmostEqual(N.initial_safe_speed_mps(-3.0, 5.1), 5.1, places=12)


class InitialState(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rds = C.load_rds(paths.rds_csv("2024-07-08"))
        cls.t0 = unix("2024-07-08", 6, 30)
        cls.tmp = tempfile.TemporaryDirectory()
        cls.net = N.Network(cls.rds, C.load_westbound_gantries(paths.gantries_csv()), MM_HI, MM_LO, cls.t0,
                            cls.t0 + 600.0).write(cls.tmp.name, 1.0)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_vehicle_can_stop_behind_the_one_ahead(self):
        self.check_every_vehicle_can_stop_behind_the_one_ahead(self.net)
        # 06:50: the free stretch above MM 59.97 ends at a queue at 8.6 m/s, ~60 m ahead of
        # its last vehicle: that one has to start below the lowest desired speed
        t0 = unix("2024-07-08", 6, 50)
        with tempfile.TemporaryDirectory() as d:
            self.check_every_vehicle_can_stop_behind_the_one_ahead(
                N.Network(self.rds, [], MM_HI, MM_LO, t0, t0 + 600.0).write(d, 1.0))

    def check_every_vehicle_can_stop_behind_the_one_ahead(self, net):
        # main edges in order and their lanes' lengths, from the network file
        lane_len = {ln.get("id"): float(ln.get("length")) for ln in ET.parse(net.net_file).getroot().iter("lane")}
        edge_start, x = {}, 0.0
        for eid in net.main_edges:
            edge_start[eid] = x
            x += lane_len["%s_%d" % (eid, C.LANES - 1)]   # the leftmost lane runs along every main edge
        lowest_desired = min(net.human.speed_factor_min, N.CONTROLLED_SPEED_FACTOR) * N.LANE_SPEED_MPS
        lanes = {}
        for veh, eid, _ in demand(net.routes_file, "vehicle"):
            if not veh.get("id").startswith("i_"):
                continue
            lane0 = 1 if len([k for k in lane_len if k.startswith(eid + "_")]) == C.LANES + 1 else 0
            main_lane = int(veh.get("departLane")) - lane0
            sp = veh.get("departSpeed")
            lanes.setdefault(main_lane, []).append((edge_start[eid] + float(veh.get("departPos")),
                                                    None if sp == "desired" else float(sp)))
        self.assertEqual(sorted(lanes), list(range(C.LANES)))
        checked, faster_than_ahead = 0, 0
        for main_lane, vs in lanes.items():
            vs.sort(reverse=True)   # downstream first
            for (x_ahead, v_ahead), (x_me, v_me) in zip(vs, vs[1:]):
                gap = x_ahead - x_me - net.human.length_m
                bound = math.sqrt((lowest_desired if v_ahead is None else v_ahead) ** 2
                                  + 2.0 * BRAKE_MPS2 * max(0.0, gap))
                # a vehicle at its desired speed starts at least at the lowest desired speed
                start = lowest_desired if v_me is None else v_me
                # tolerance: positions written to 0.1 m and read back along the lanes' lengths
                self.assertLessEqual(start, bound + 0.05, "lane %d at x %.1f: %s m/s, %.1f m behind %s m/s"
                                     % (main_lane, x_me, v_me or "desired", gap, v_ahead or "desired"))
                checked += 1
                faster_than_ahead += v_me is not None and v_ahead is not None and v_me > v_ahead + 1.0
        # the window holds queues next to free flow: many faster-than-ahead starts, all within the bound
        self.assertGreater(checked, 500)
        self.assertGreater(faster_than_ahead, 0)

    def test_each_named_route_is_the_one_sumos_router_finds(self):
        # SUMO's own router (duarouter) on a trip per named route, from its first edge to its
        # last: the same edges (network.route_edges walks the corridor by its own tables)
        root = ET.parse(self.net.routes_file).getroot()
        named = {r.get("id"): r.get("edges").split() for r in root.iter("route")}
        self.assertGreater(len(named), 50)
        with tempfile.TemporaryDirectory() as d:
            trips, routed = os.path.join(d, "trips.xml"), os.path.join(d, "routed.xml")
            with open(trips, "w") as f:
                f.write("<routes>\n" + "".join('  <trip id="%s" depart="0" from="%s" to="%s"/>\n' % (rid, e[0], e[-1])
                                                for rid, e in sorted(named.items())) + "</routes>\n")
            subprocess.run([sumo_binary("duarouter"), "-n", self.net.net_file, "-r", trips, "-o", routed,
                            "--no-warnings", "true", "--no-step-log", "true"], check=True, capture_output=True)
            found = {v.get("id"): v.find("route").get("edges").split()
                     for v in ET.parse(routed).getroot().iter("vehicle")}
        self.assertEqual(found, named)
        # every vehicle and flow takes a named route
        for tag in ("vehicle", "flow"):
            for el in root.iter(tag):
                self.assertIn(el.get("route"), named, el.attrib)

    def test_a_vehicle_leaving_at_the_next_exit_starts_in_a_lane_that_leads_onto_it(self):
        # from the network file's connections: the lanes of each main edge that lead straight
        # onto an off-ramp; a vehicle in another lane of that edge could not reach the exit
        # (SUMO stops it dead at the lane's end: the collision at t = 2.7 s of the first 10 s)
        root = ET.parse(self.net.net_file).getroot()
        onto = {}
        for c in root.iter("connection"):
            if c.get("to", "").startswith("off") and not c.get("from", "").startswith(":"):
                onto.setdefault((c.get("from"), c.get("to")), set()).add(c.get("fromLane"))
        self.assertGreater(len(onto), 5)
        leaving_here = 0
        for veh, origin, destination in demand(self.net.routes_file, "vehicle"):
            lanes = onto.get((origin, destination))
            if veh.get("id").startswith("i_") and lanes is not None:
                self.assertIn(veh.get("departLane"), lanes, veh)
                leaving_here += 1
        self.assertGreater(leaving_here, 0)

    def test_first_seconds_at_full_penetration_without_collision(self):
        with tempfile.TemporaryDirectory() as work:
            sched = os.path.join(work, "schedule.csv")
            with open(sched, "w") as f:
                f.write("time_s,gantry_id,mph\n")   # no posted limit: the drivers' set speed
            row = run(RunConfig(rds=self.rds.path, gantries=paths.gantries_csv(), schedule=sched, penetration=1.0,
                                style="normal", seed=1, work_dir=work, start_unix=self.t0, duration_s=10.0,
                                mm_hi=MM_HI, mm_lo=MM_LO))
        self.assertEqual(row["collisions"], 0, row)


class MainLineInflow(unittest.TestCase):
    def test_inserted_as_the_top_station_counted_with_its_drivers(self):
        rds = C.load_rds(paths.rds_csv("2024-07-08"))
        t0, window_s = rds.times_unix[0], 600.0   # 06:00:30, the first two demand intervals
        top = max(rds.stations_mm)
        counted = sum(rds.volume_veh[(top, t)] for t in rds.times_unix if t0 <= t < t0 + window_s)
        speeds = [rds.speed_mph[(top, t)] for t in rds.times_unix if t0 <= t < t0 + window_s]
        measured_mps = sum(speeds) / len(speeds) * C.MPS_PER_MPH
        self.assertGreater(measured_mps, C.CONGESTED_MPH * C.MPS_PER_MPH)   # free flow: no congested inflow rule
        with tempfile.TemporaryDirectory() as d:
            net = N.Network(rds, [], MM_HI, MM_LO, t0, t0 + 2 * window_s).write(d, PENETRATION)
            trips = os.path.join(d, "trips.xml")
            subprocess.run(sumo_command(net, 1, window_s, -1) + ["--tripinfo-output", trips,
                                                                 "--tripinfo-output.write-unfinished", "true"],
                           check=True, capture_output=True)
            vtypes = {t.get("id"): t.attrib for t in ET.parse(net.routes_file).getroot().iter("vType")}
            inserted = [t for t in ET.parse(trips).getroot().iter("tripinfo") if t.get("id").startswith("f_")]
        main = [t for t in inserted if t.get("id").startswith("f_m0_")]
        ramps = [t for t in inserted if not t.get("id").startswith("f_m0_")]
        # the drivers of the README's model section: from an on-ramp lcAssertive 3, from the
        # main line SUMO's default 1, lcSpeedGain 0.2 for both
        for group, human_lc_assertive in ((main, MAIN_LC_ASSERTIVE), (ramps, RAMP_LC_ASSERTIVE)):
            humans = [t for t in group if t.get("vType") != N.CONTROLLED_VTYPE_ID]
            self.assertGreater(len(humans), 250)
            self.assertEqual({float(vtypes[t.get("vType")]["lcAssertive"]) for t in humans}, {human_lc_assertive})
            self.assertEqual({float(vtypes[t.get("vType")]["lcSpeedGain"]) for t in humans}, {0.2})
        # the controlled share p of the main line's vehicles (all of them get in there; on the
        # ramps the controlled vehicles, with SUMO's smaller gaps, get in before waiting humans):
        # binomial, p = 0.1 over > 600 draws has a standard deviation below 0.013
        share = sum(t.get("vType") == N.CONTROLLED_VTYPE_ID for t in main) / len(main)
        self.assertLess(abs(share - PENETRATION), 0.04, (len(main), share))
        delays = [float(t.get("departDelay")) for t in main]
        depart_mps = sum(float(t.get("departSpeed")) for t in main) / len(main)
        print("main line: %d inserted of %d counted, mean delay %.1f s, mean depart speed %.2f m/s (measured %.2f)"
              % (len(main), counted, sum(delays) / len(delays), depart_mps, measured_mps))
        self.assertGreaterEqual(len(main), 0.85 * counted)
        self.assertLess(sum(delays) / len(delays), 20.0)
        self.assertGreater(depart_mps, 0.9 * measured_mps)


class DemandCounts(unittest.TestCase):
    """SUMO generates the vehicles the data counted: the main line the top station's count over
    the window, each on-ramp its derived flow (corridor.derive_ramps) over each interval; no
    systematic excess. (SUMO's vehsPerHour flows, written before, gave half a vehicle too many
    per flow: 1804 vehicles in the first 10 min against 1745.)"""

    def test_generated_vehicles_match_the_counts(self):
        rds = C.load_rds(paths.rds_csv("2024-07-08"))
        t0, window_s = rds.times_unix[0], 600.0   # 06:00:30, two demand intervals
        top = max(rds.stations_mm)
        with tempfile.TemporaryDirectory() as d:
            network = N.Network(rds, [], MM_HI, MM_LO, t0, t0 + window_s)
            net = network.write(d, PENETRATION)
            trips = os.path.join(d, "trips.xml")
            # every vehicle SUMO made from the flows by the window's end, on the road or waiting
            subprocess.run(sumo_command(net, 1, window_s, -1) + [
                "--tripinfo-output", trips, "--tripinfo-output.write-unfinished", "true",
                "--tripinfo-output.write-undeparted", "true"], check=True, capture_output=True)
            made = {}
            for t in ET.parse(trips).getroot().iter("tripinfo"):
                if t.get("id").startswith("f_"):
                    origin = t.get("id").split("_")[1]
                    made[origin] = made.get(origin, 0) + 1
            streams = {}
            for _, origin, destination in demand(net.routes_file, "flow"):
                streams.setdefault(origin, set()).add(destination)
        want = {"m0": sum(rds.volume_veh[(top, t)] for t in rds.times_unix if t0 <= t < t0 + window_s)}
        for r in network.ramps:
            if r.kind == "on":
                want["on%.3f" % r.mm] = sum(q * min(C.DEMAND_INTERVAL_S, window_s - i * C.DEMAND_INTERVAL_S) / 3600.0
                                            for i, q in enumerate(r.flows_veh_h))
        print("vehicles made / counted per origin: " + ", ".join(
            "%s %d/%.1f" % (o, made.get(o, 0), want[o]) for o in sorted(want)))
        self.assertEqual(set(made), set(want))
        self.assertGreater(len(want), 5)
        for o in want:
            # each stream (one per destination) within half a vehicle of its share
            self.assertLessEqual(abs(made[o] - want[o]), 0.5 * len(streams[o]) + 1e-9, (o, made[o], want[o]))
        # no excess overall: the streams' roundings have either sign (the old flows: +5 %)
        self.assertLess(abs(sum(made.values()) - sum(want.values())), 0.01 * sum(want.values()),
                        (sum(made.values()), sum(want.values())))


class RampDriversMerge(unittest.TestCase):
    @staticmethod
    def _ramp_drivers(duration_s, merged_lc_assertive):
        """Runs the whole corridor from 06:30 at p = 0, with the variant human/merged_lc_assertive
        when given; at 1 Hz (the switch happens inside the step, before the observer) each human
        from an on-ramp -> [(merging, vType, lcAssertive of its lane-change model, speed factor)],
        merging: on its on-ramp or on lane 0 of a 5-lane main edge (SUMO's network)."""
        seen, lanes = {}, {}

        def observe(sim, t_s):
            if round(t_s * 10) % 10:
                return
            for vid, (vtype, road, lane, speed_factor, lc_assertive, _) in sim.vehicle_types("f_on").items():
                if vtype == N.CONTROLLED_VTYPE_ID or not road or road.startswith(":"):
                    continue
                if road.startswith("m"):
                    key = "%s_%d" % (road, lane)
                    if key not in lanes:
                        lanes[key] = sim.edge_lanes(key)
                    merging = lanes[key] == C.LANES + 1 and lane == 0
                else:
                    merging = road.startswith("on")   # its on-ramp ("off...": it has left at an exit)
                seen.setdefault(vid, []).append((merging, vtype, float(lc_assertive), speed_factor))

        variant = {} if merged_lc_assertive is None else {"human/merged_lc_assertive": merged_lc_assertive}
        with tempfile.TemporaryDirectory() as work:
            sched = os.path.join(work, "schedule.csv")
            with open(sched, "w") as f:
                f.write("time_s,gantry_id,mph\n")
            run(RunConfig(rds=paths.rds_csv("2024-07-08"), gantries=paths.gantries_csv(), schedule=sched,
                          penetration=0.0, style="normal", seed=1, work_dir=work,
                          start_unix=unix("2024-07-08", 6, 30), duration_s=duration_s, mm_hi=MM_HI, mm_lo=MM_LO,
                          controller_params=variant), observer=observe)
        return seen

    def test_assertive_on_the_ramp_and_acceleration_lane_only(self):
        seen = self._ramp_drivers(120.0, MERGED_LC_ASSERTIVE)
        # the lane-change model's own parameter (SUMO's LC2013 keeps its vType's); the vType
        # (where the driver came from) stays
        wrong = [(vid, s) for vid, samples in seen.items() for s in samples
                 if s[1] != N.HUMAN_RAMP_VTYPE_ID or s[2] != (RAMP_LC_ASSERTIVE if s[0] else MERGED_LC_ASSERTIVE)]
        self.assertEqual(wrong[:5], [], "%d samples with the wrong vType or lcAssertive" % len(wrong))
        switched = [vid for vid, samples in seen.items() if {s[0] for s in samples} == {True, False}]
        print("ramp drivers seen: %d, seen both merging and merged: %d" % (len(seen), len(switched)))
        self.assertGreater(len(switched), 50)
        self.assertEqual([vid for vid, samples in seen.items() if len({s[3] for s in samples}) > 1], [])

    def test_the_model_keeps_them_assertive_on_the_main_line(self):
        # the README's model: merged_lc_assertive = ramp_lc_assertive (3), no switch
        seen = self._ramp_drivers(60.0, None)
        merged = [s for samples in seen.values() for s in samples if not s[0]]
        self.assertGreater(len(merged), 100)
        self.assertEqual({s[2] for samples in seen.values() for s in samples}, {RAMP_LC_ASSERTIVE})


if __name__ == "__main__":
    unittest.main()
