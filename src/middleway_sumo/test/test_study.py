"""middleway_sumo end to end on a short network (MM 61.0 -> 59.0, 3.2 km, 07:00 + 120 s of the
real 2024-07-08 morning): no collision at p = 0, 0.1, 1; at p = 1 the controlled vehicles
keep to the posted limit; the same sweep on 2 Ray workers and serially gives the same table;
bad arguments exit 2 with a message; a failing run is recorded and the sweep goes on; plot_study's
lines start every style at the humans-only p = 0 runs."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

from middleway_sumo.ros import paths

HERE = os.path.dirname(os.path.abspath(__file__))
RDS = paths.rds_csv("2024-07-08")
STUDY = os.path.join(HERE, "..", "tools", "study")
WINDOW = ["--rds", RDS, "--start", "07:00", "--duration", "120", "--mm-hi", "61.0", "--mm-lo", "59.0"]


def study(*args):
    return subprocess.run([sys.executable, STUDY] + list(args), capture_output=True, text=True, timeout=600)


def rows(out):
    with open(os.path.join(out, "results.csv"), newline="") as f:
        return sorted(csv.DictReader(f), key=lambda r: (r["penetration"], r["style"], r["seed"]))


class Study(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="mw_sumo_test_")
        cls.serial = os.path.join(cls.tmp, "serial")
        cls.ray = os.path.join(cls.tmp, "ray")
        cls.r_serial = study(*WINDOW, "--penetration", "0,0.1,1", "--style", "normal", "--seeds", "1",
                             "--out", cls.serial, "--workers", "0")
        cls.r_ray = study(*WINDOW, "--penetration", "0,0.1,1", "--style", "normal", "--seeds", "1",
                          "--out", cls.ray, "--workers", "2", "--inject-failure")

    def test_runs_and_no_collision(self):
        self.assertEqual(self.r_serial.returncode, 0, self.r_serial.stderr[-2000:])
        rs = rows(self.serial)
        self.assertEqual([float(r["penetration"]) for r in rs], [0.0, 0.1, 1.0])
        for r in rs:
            self.assertEqual(r["error"], "")
            self.assertEqual(int(r["collisions"]), 0, r)
            # traffic flowed through (a 3.2 km window in 120 s: a conservative lower bound)
            self.assertGreater(float(r["out_per_hour"]), 100.0, r)

    def test_full_penetration_keeps_to_the_limit(self):
        # At p = 1 every vehicle runs the law v_des = min(max(v_pr - offset, v_vsl), v_set):
        # the vehicles ahead are controlled too, so v_pr - offset can stay above v_vsl only
        # while faster (uncontrolled-speed) traffic is in view: almost all vehicle-time at or
        # below the limit (+0.5 m/s; the rest is vehicles inserted at the lane speed and braking
        # down to the limit after they appear); at p = 0.1 the humans around set v_pr.
        rs = {float(r["penetration"]): r for r in rows(self.serial)}
        full, tenth = rs[1.0], rs[0.1]
        self.assertGreaterEqual(float(full["vsl_compliance_controlled"]), 0.85, full)
        self.assertGreater(float(full["vsl_compliance_all"]), float(rs[0.0]["vsl_compliance_all"]))
        self.assertLess(float(full["share_mode_middleway"]), float(tenth["share_mode_middleway"]))

    def test_ray_equals_serial_and_failure_recorded(self):
        self.assertEqual(self.r_ray.returncode, 1, self.r_ray.stderr[-2000:])  # one injected failure
        ray_rows = rows(self.ray)
        failed = [r for r in ray_rows if r["error"]]
        self.assertEqual(len(failed), 1)
        self.assertIn("injected failure", failed[0]["error"])
        ok = [r for r in ray_rows if not r["error"]]
        serial = [r for r in rows(self.serial) if (r["penetration"], r["style"], r["seed"]) in
                  {(o["penetration"], o["style"], o["seed"]) for o in ok}]
        self.assertEqual(len(ok), 2)
        self.assertEqual(ok, serial)

    def test_progress_within_a_run(self):
        # a run reports each simulated minute: the 120 s window's first run is half done after
        # one, while the other two wait
        self.assertIn("] 0 done (0 failed), 1 running (50 %), 2 left", self.r_serial.stderr)
        self.assertIn("] 2 done (0 failed), 1 running (100 %), 0 left", self.r_serial.stderr)

    def test_rerun_skips_done_runs(self):
        r = study(*WINDOW, "--penetration", "0,0.1,1", "--style", "normal", "--seeds", "1",
                  "--out", self.serial, "--workers", "0")
        self.assertEqual(r.returncode, 0, r.stderr[-1000:])
        self.assertIn("3 runs already in", r.stderr)
        self.assertEqual(len(rows(self.serial)), 3)

    def test_fcw_events_column(self):
        # the controlled vehicles' forward-collision warnings (rising edges), a whole count;
        # none without controlled vehicles
        rs = {float(r["penetration"]): r for r in rows(self.serial)}
        for r in rs.values():
            self.assertGreaterEqual(int(r["fcw_events"]), 0, r)
        self.assertEqual(int(rs[0.0]["fcw_events"]), 0)


    def test_bad_arguments(self):
        out = os.path.join(self.tmp, "bad")
        cases = [(["--penetration", "1.5"], "outside [0, 1]"),
                 (["--penetration", "0", "--style", "fast"], "unknown fast"),
                 (["--penetration", "0", "--rds", "/nonexistent.csv"], "no such file"),
                 (["--penetration", "0", "--ray-address", "127.0.0.1:9"], "unreachable"),
                 (["--penetration", "0", "--controller-param", "speed_controller/cbf_t_min_s=0.1"], "cbf_t_min_s"),
                 (["--penetration", "0", "--controller-param", "cbf_t_min_s"], "expected NAME=NUMBER"),
                 (["--penetration", "0", "--controller-param", "speed_controller/kp=fast"], "expected NAME=NUMBER"),
                 # the driver's lane changes: SUMO's lcAssertive within [0.1, 10], no other driver/ name
                 (["--penetration", "0", "--controller-param", "driver/lc_assertive=0"],
                  "--controller-param: driver/lc_assertive = 0 outside [0.1, 10]"),
                 (["--penetration", "0", "--controller-param", "driver/lc_assertive=nan"],
                  "--controller-param: driver/lc_assertive = nan outside [0.1, 10]"),
                 (["--penetration", "0", "--controller-param", "driver/lc_assertive=inf"],
                  "--controller-param: driver/lc_assertive = inf outside [0.1, 10]"),
                 # whether the driver lets a signalling neighbour in: a gap in [0, the ACC's lead range]
                 (["--penetration", "0", "--controller-param", "driver/yield_range_m=-1"],
                  "--controller-param: driver/yield_range_m = -1 outside [0, 250]"),
                 (["--penetration", "0", "--controller-param", "driver/yield_range_m=251"],
                  "--controller-param: driver/yield_range_m = 251 outside [0, 250]"),
                 (["--penetration", "0", "--controller-param", "driver/yield_range_m=nan"],
                  "--controller-param: driver/yield_range_m = nan outside [0, 250]"),
                 (["--penetration", "0", "--controller-param", "driver/yield_range_m=inf"],
                  "--controller-param: driver/yield_range_m = inf outside [0, 250]"),
                 (["--penetration", "0", "--controller-param", "driver/lc_cooperative=1"],
                  "--controller-param: unknown parameter driver/lc_cooperative"),
                 # the human drivers' variant: a ramp driver's lcAssertive after its merge, [0.1, 10]
                 (["--penetration", "0", "--controller-param", "human/merged_lc_assertive=0"],
                  "--controller-param: human/merged_lc_assertive = 0 outside [0.1, 10]"),
                 (["--penetration", "0", "--controller-param", "human/merged_lc_assertive=nan"],
                  "--controller-param: human/merged_lc_assertive = nan outside [0.1, 10]"),
                 (["--penetration", "0", "--controller-param", "human/merged_lc_assertive=inf"],
                  "--controller-param: human/merged_lc_assertive = inf outside [0.1, 10]"),
                 (["--penetration", "0", "--controller-param", "human/tau_s=1"],
                  "--controller-param: unknown parameter human/tau_s"),
                 # the table in self.serial holds the car's own laws: no runs of a variant added to it
                 (["--penetration", "0", "--controller-param", "speed_controller/cbf_t_min_s=1",
                   "--out", self.serial], "use another --out"),
                 # nor runs of another window or span: the key (day, p, style, seed) would take
                 # them as done
                 (["--penetration", "0", "--start", "07:01", "--out", self.serial],
                  "--out %s holds runs of --start 07:00:00 (this command: --start 07:01:00): use another --out" % self.serial),
                 (["--penetration", "0", "--duration", "60", "--mm-lo", "59.5", "--out", self.serial],
                  "holds runs of --duration 120, --mm-lo 59 (this command: --duration 60, --mm-lo 59.5)")]
        with open(os.path.join(self.serial, "results.csv")) as f:
            table = f.read()
        for extra, msg in cases:
            args = WINDOW + ["--out", out] + extra
            r = study(*args)
            self.assertEqual(r.returncode, 2, (extra, r.stderr))
            self.assertIn(msg, r.stderr, extra)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        with open(os.path.join(self.serial, "results.csv")) as f:
            self.assertEqual(f.read(), table)


class DesignVariant(unittest.TestCase):
    def test_a_shorter_barrier_time_gap_binds_less(self):
        # --controller-param speed_controller/cbf_t_min_s=1: the barrier's standoff t_min v + s_min
        # with t_min 1 s instead of the paper's 2 s, a larger safe set, so at p = 1 (every lead a
        # controlled vehicle) the barrier decides less of the time (CBF mode) than with the car's
        # own numbers. (The minimum time headway is no test of it: it comes from the moments a
        # vehicle changes lanes in front of another.)
        with tempfile.TemporaryDirectory() as d:
            r = study(*WINDOW, "--penetration", "1", "--style", "normal", "--seeds", "1", "--out", d,
                      "--workers", "0", "--controller-param", "speed_controller/cbf_t_min_s=1")
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            (row,) = rows(d)
        with tempfile.TemporaryDirectory() as d:
            r = study(*WINDOW, "--penetration", "1", "--style", "normal", "--seeds", "1", "--out", d, "--workers", "0")
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            (own,) = rows(d)
        self.assertEqual(row["error"], "")
        self.assertEqual(row["controller_params"], "speed_controller/cbf_t_min_s=1")
        self.assertEqual(own["controller_params"], "")
        self.assertLess(float(row["share_mode_cbf"]), float(own["share_mode_cbf"]), (row, own))


class DriverVariant(unittest.TestCase):
    def test_lane_change_assertiveness_reaches_the_controlled_vtype(self):
        # driver/lc_assertive=3 is SUMO's vType attribute lcAssertive of the controlled vehicles
        # (SUMO's name, from its documentation of LC2013), next to a pipeline parameter, which
        # still reaches the C++ run (it refuses unknown names, so driver/ must not reach it);
        # without the variant the controlled vType leaves lcAssertive to SUMO's default
        import xml.etree.ElementTree as ET
        from middleway_sumo.core import corridor as C
        from middleway_sumo.core import simulation as S
        rds = C.load_rds(RDS)
        t0 = rds.times_unix[0] + 3570.0   # 07:00 local
        got = {}
        for name, params in (("variant", {"driver/lc_assertive": 3.0, "speed_controller/cbf_t_min_s": 1.0}),
                             ("own", {})):
            with tempfile.TemporaryDirectory() as work:
                sched = os.path.join(work, "schedule.csv")
                with open(sched, "w") as f:
                    f.write("time_s,gantry_id,mph\n")
                row = S.run(S.RunConfig(rds=RDS, gantries=paths.gantries_csv(), schedule=sched, penetration=1.0,
                                        style="normal", seed=1, work_dir=work, start_unix=t0, duration_s=5.0,
                                        mm_hi=61.0, mm_lo=59.0, controller_params=params))
                self.assertGreater(row["controlled_vehicle_s"], 0.0)
                types = {t.get("id"): t.attrib for t in ET.parse(os.path.join(work, "corridor.rou.xml")).iter("vType")}
            got[name] = types
        self.assertEqual(got["variant"]["middleway_d"].get("lcAssertive"), "3")
        self.assertNotIn("lcAssertive", got["own"]["middleway_d"])
        # the humans keep their own (the speed field's RMSE choice) either way
        self.assertEqual(got["variant"]["human_d"]["lcAssertive"], got["own"]["human_d"]["lcAssertive"])

    def test_letting_neighbours_in_reaches_the_run_not_the_pipeline(self):
        # driver/yield_range_m is an argument of the C++ run (SumoFleetConfig::yield_range_m),
        # neither a pipeline parameter (which the pipeline would refuse) nor a vType attribute
        from middleway_sumo.core import simulation as S
        pipeline, vtype, human, run_args = S.split_variant({"driver/yield_range_m": 120.0,
                                                            "speed_controller/cbf_t_min_s": 1.0})
        self.assertEqual(run_args, {"yield_range_m": 120.0})
        self.assertEqual((pipeline, vtype, human), ({"speed_controller/cbf_t_min_s": 1.0}, {}, {}))
        self.assertEqual(S.variant_error({"driver/yield_range_m": 120.0}), "")


class LettingNeighboursIn(unittest.TestCase):
    """driver/yield_range_m: the nearest vehicle ahead in an adjacent lane whose blinker points
    into the controlled car's lane, within the range, is the car's lead; one signalling the
    other way, one out of range, or any with the variant off (0, the car's ACC) is not. A
    straight 2-lane road, 20 s: a neighbour creeping at 0.1 m/s (its vType's maxSpeed) starts
    150 m ahead of the car in the other lane, the car at 20 m/s; neither changes lanes, the
    blinker is set each step (SUMO's signal bits: 1 right, 2 left), no posted limit (set speed 32 m/s).
    By hand, with the neighbour as lead at gap s < 150 m: u_safe = 0.1 / 2 (s - (2.0 x 20 + 15))
    + (0.1 - 20) / 2 < -5 m/s^2, below the ACC's floor of -3.5: the car brakes (its warning and
    the driver's takeover as for any lead) and stays behind it (a stop from 20 m/s at 3.5 m/s^2
    takes 57 m); without it u_nom = 0.8 (v_ramp - v) >= 0 keeps the car at 20 m/s or above, and
    it passes the neighbour within 8 s."""

    def drive(self, car_lane, neighbour_lane, signals, yield_range_m):
        from middleway_sumo.core import env
        env.setup()
        import numpy as np
        from middleway_sumo.core import simulation as S
        from middleway_sumo.core.network import CONTROLLED_VTYPE_ID
        with tempfile.TemporaryDirectory() as work:
            nod, edg, net, rou = (os.path.join(work, n) for n in ("r.nod.xml", "r.edg.xml", "r.net.xml", "r.rou.xml"))
            with open(nod, "w") as f:
                f.write('<nodes><node id="a" x="0" y="0"/><node id="b" x="2000" y="0"/></nodes>\n')
            with open(edg, "w") as f:
                f.write('<edges><edge id="road" from="a" to="b" numLanes="2" speed="40"/></edges>\n')
            subprocess.run([env.sumo_binary("netconvert"), "-n", nod, "-e", edg, "-o", net, "--no-warnings", "true"],
                           check=True, capture_output=True)
            with open(rou, "w") as f:
                f.write('<routes><vType id="creep" maxSpeed="0.1" length="4.8"/>\n'
                        '<vType id="%s" length="4.6" minGap="2.5" accel="2.0" decel="3.5" emergencyDecel="9"/>\n'
                        '<route id="r" edges="road"/></routes>\n' % CONTROLLED_VTYPE_ID)
            sumo_args = [env.sumo_binary("sumo"), "-n", net, "-r", rou, "--step-length", str(S.STEP_S),
                         "--no-step-log", "true", "--no-warnings", "true"]
            sim = S.open_run(sumo_args, "road_1", S.STYLES["normal"], 1, visible_roads="r:", sampled_roads="",
                             driver_run_args={"yield_range_m": yield_range_m})
            try:
                sim.set_gantries([-1.0])
                sim.add_vehicle("car", "r", CONTROLLED_VTYPE_ID, str(car_lane), "500", "20")
                sim.add_vehicle("neighbour", "r", "creep", str(neighbour_lane), "654.8", "0")
                t = sim.advance()
                for vid in ("car", "neighbour"):
                    sim.set_lane_change_mode(vid, 0)
                speeds, xs = [], []
                while t < 20.0:
                    sim.set_signals("neighbour", signals)   # SUMO holds a set signal for one step
                    t = sim.advance()
                    _, _, _, states = sim.control(1000.0 + t, np.array([float("nan")]), False, True)
                    speeds += [v for _, _, v, _ in states]
                    xs += [x for _, x, _, _ in states]
                counts = sim.counts
            finally:
                sim.close()
        return speeds, xs, counts

    def test_a_neighbour_signalling_into_the_lane_is_let_in(self):
        for car_lane, neighbour_lane, signals in ((1, 0, 2), (0, 1, 1)):   # from the right, from the left
            with self.subTest(car_lane=car_lane, neighbour_lane=neighbour_lane):
                speeds, xs, counts = self.drive(car_lane, neighbour_lane, signals, 250.0)
                self.assertLess(max(xs) - xs[0], 150.0 - 4.8)           # stayed behind it
                self.assertEqual(counts["collisions"], 0)
                self.assertGreater(counts["yield_steps"], 100)

    def test_no_neighbour_let_in_otherwise(self):
        for why, args in (("variant off", (1, 0, 2, 0.0)), ("blinker away", (1, 0, 1, 250.0)),
                          ("blinker away, left lane", (0, 1, 2, 250.0))):
            with self.subTest(why):
                speeds, xs, counts = self.drive(*args)
                self.assertGreaterEqual(min(speeds), 19.9)
                self.assertGreater(max(xs) - xs[0], 150.0 + 4.6)        # passed it
                self.assertEqual(counts["yield_steps"], 0)

    def test_only_within_the_range(self):
        # the gap starts at 147.5 m (150 less the car's minGap 2.5) and closes at 20-24 m/s: above
        # 100 m for the first 2 s (at most 2 m/s^2 of acceleration), then the car lets it in
        speeds, xs, counts = self.drive(1, 0, 2, 100.0)
        self.assertGreaterEqual(min(speeds[:20]), 19.9)
        self.assertLess(max(xs) - xs[0], 150.0 - 4.8)
        self.assertGreater(counts["yield_steps"], 100)


class CollisionClasses(unittest.TestCase):
    """core/collision_class.py on rows as the collisions tool writes them (CSV text), each a
    collision the README classified by hand (section "Collisions: who and why")."""
    BASE = {"t_s": "424.6", "collider_type": "middleway_d", "victim_type": "human_d", "type": "collision",
            "lane": "m0_2", "pos_m": "226.1", "victim_speed_mps": "0.85", "lane_length_m": "296.6",
            "collider_initial": "False", "victim_initial": "False", "collider_lane_changes_5s": "0",
            "victim_lane_changes_5s": "1", "collider_teleport_ended_s_ago": "", "victim_teleport_ended_s_ago": ""}

    def test_the_hand_classified_ones(self):
        from middleway_sumo.core.collision_class import classify, count
        cases = [
            # the multi-seed sweep's (p = 0.1 Normal seed 1, t = 424.6 s): the human changed lane 1.6 s before
            ({}, ("cut_in", "controlled->human")),
            # p = 1 Sport: the collider came out of a teleport 0.1 s before, onto a vehicle at the lane's start
            ({"victim_type": "middleway_d", "collider_teleport_ended_s_ago": "0.1", "pos_m": "4.6",
              "victim_lane_changes_5s": "0", "collider_lane_changes_5s": "1"}, ("teleport", "controlled->controlled")),
            # p = 1 Normal before the merge fix: the victim stopped dead at the acceleration lane's end
            ({"victim_type": "middleway_d", "lane": "m1_0", "pos_m": "272.0", "lane_length_m": "275.4",
              "victim_speed_mps": "0.0", "victim_lane_changes_5s": "0"}, ("lane_end", "controlled->controlled")),
            # p = 1 with the drivers' lcAssertive 3 (t = 1725.6 s): the collider merged from the
            # acceleration lane 1.7 s before onto a vehicle standing near the end of an edge
            # whose lane goes on: the merge, not the lane's end
            ({"victim_type": "middleway_d", "lane": "m52_1", "pos_m": "217.0", "lane_length_m": "222.3",
              "victim_speed_mps": "0.0", "victim_lane_changes_5s": "0", "collider_lane_changes_5s": "1"},
             ("collider_lane_change", "controlled->controlled")),
            # the off-ramp diverges before the lead from the radar: SUMO's type junction
            ({"type": "junction", "lane": ":off63.315_0_0", "victim_lane_changes_5s": "0"},
             ("sumo_junction", "controlled->human")),
            # the start-state one: two initial vehicles, t = 2.7 s
            ({"t_s": "2.7", "collider_initial": "True", "victim_initial": "True", "victim_speed_mps": "0.0",
              "pos_m": "186.0", "lane_length_m": "188.5", "victim_lane_changes_5s": "0"},
             ("start_state", "controlled->human")),
            # no lane change of either, the victim moving mid-lane: the collider ran into its own lead
            ({"victim_lane_changes_5s": "0", "victim_speed_mps": "5.0"}, ("rear_end", "controlled->human")),
            ({"collider_type": "human_d", "victim_type": "middleway_d", "victim_lane_changes_5s": "0",
              "collider_lane_changes_5s": "1"}, ("collider_lane_change", "human->controlled")),
            # the whole morning at p = 0.1 (t = 7347 s): the car changed lanes 1.9 s before, the
            # ramp driver 1.2 s before, into the car's lane 11.4 m ahead of it: the ramp driver's cut-in
            ({"collider_lane_changes_5s": "1", "collider_since_lane_change_s": "1.9",
              "victim_since_lane_change_s": "1.2", "victim_type": "human_ramp_d", "victim_speed_mps": "2.33"},
             ("cut_in", "controlled->human")),
            # both changed, the collider last (0.4 s before, the victim 3.0 s): the collider's change
            ({"collider_lane_changes_5s": "1", "collider_since_lane_change_s": "0.4",
              "victim_since_lane_change_s": "3.0"}, ("collider_lane_change", "controlled->human")),
        ]
        for change, want in cases:
            self.assertEqual(classify(dict(self.BASE, **change)), want, change)
        n, text = count([dict(self.BASE), dict(self.BASE), dict(self.BASE, type="junction")])
        self.assertEqual(n, {("cut_in", "controlled->human"): 2, ("sumo_junction", "controlled->human"): 1})
        self.assertEqual(text, "cut_in controlled->human 2, sumo_junction controlled->human 1")


class WholeCorridorStart(unittest.TestCase):
    def test_the_whole_corridor_starts_from_a_free_flowing_morning(self):
        # 06:30 of 2024-07-08: stations upstream measure more than the slowest drivers' desired
        # speed (0.75 x 70 mph); SUMO refuses such a depart speed, and the run used to fail at t = 0.
        with tempfile.TemporaryDirectory() as d:
            r = study("--rds", RDS, "--start", "06:30", "--duration", "10", "--penetration", "0.1",
                      "--style", "normal", "--seeds", "1", "--out", d, "--workers", "0")
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            (row,) = rows(d)
            self.assertEqual(row["error"], "")
            self.assertGreater(float(row["mean_speed_mps"]), 0.0)


class ResumeOlderTable(unittest.TestCase):
    def test_row_appended_under_the_existing_header(self):
        # A results.csv written before a column was added: the resumed run's values must stay
        # under their own names (the columns of the file), the rows already there untouched.
        from middleway_sumo.core import study as S
        old = [c for c in S.COLUMNS if c != "fcw_events"]
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "results.csv")
            with open(path, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=old)
                w.writeheader()
                w.writerow({c: "1" for c in old})
            row = {c: "2" for c in S.COLUMNS}
            row["fcw_events"] = 7
            row["error"] = ""
            S.append_row(path, row)
            with open(path, newline="") as f:
                got = list(csv.reader(f))
        self.assertEqual(got[0], old)
        self.assertEqual(got[1], ["1"] * len(old))
        self.assertEqual(got[2], ["2"] * (len(old) - 1) + [""])



class ToolsRefuseBadArguments(unittest.TestCase):
    """Every tool that takes the RDS window (core/args.py) refuses a bad one with exit 2 and one
    line naming the flag, before it simulates anything; the tools that write results refuse to
    replace a user's earlier ones. The file's span, 06:00:30-10:00 local, is from the file."""
    TOOLS = {"study": ["--penetration", "0.1"], "collisions": [], "station_fit": [], "benchmark": []}
    CASES = [(["--start", "25:00"], "--start '25:00': expected HH:MM or HH:MM:SS"),
             (["--start", "7"], "--start '7': expected HH:MM or HH:MM:SS"),
             (["--start", "07:00:60"], "--start '07:00:60': expected HH:MM or HH:MM:SS"),
             (["--start", "07:00:00:00"], "--start '07:00:00:00': expected HH:MM or HH:MM:SS"),
             (["--start", "06:00:29"], "--start 06:00:29 outside the file's time span (06:00:30-10:00:00 local)"),
             (["--start", "05:00"], "--start 05:00 outside the file's time span (06:00:30-10:00:00 local)"),
             (["--duration", "-5"], "--duration -5: must be finite and > 0 s"),
             (["--duration", "nan"], "--duration nan: must be finite and > 0 s"),
             (["--duration", "inf"], "--duration inf: must be finite and > 0 s"),
             (["--start", "09:50", "--duration", "1200"], "--duration 1200: the window ends after the file's last bin"),
             (["--mm-hi", "59", "--mm-lo", "61"], "--mm-hi/--mm-lo 59/61: need 53.3 <= lo < hi <= 70.1"),
             (["--mm-hi", "80"], "--mm-hi/--mm-lo 80/"),
             (["--mm-hi", "nan"], "--mm-hi/--mm-lo nan/"),
             (["--mm-lo=-inf"], "/-inf: need 53.3 <= lo < hi <= 70.1"),
             (["--penetration", "1.5"], "--penetration 1.5 outside [0, 1]"),
             (["--penetration", "nan"], "--penetration nan outside [0, 1]"),
             (["--penetration", "inf"], "--penetration inf outside [0, 1]"),
             (["--rds", "/nonexistent.csv"], "--rds /nonexistent.csv: no such file")]

    def tool(self, name, *args):
        return subprocess.run([sys.executable, os.path.join(HERE, "..", "tools", name)] + list(args),
                              capture_output=True, text=True, timeout=120)

    def test_bad_window(self):
        with tempfile.TemporaryDirectory() as d:
            garbage = os.path.join(d, "garbage.csv")
            with open(garbage, "w") as f:
                f.write("not,an,rds,file\n1,2,3,4\n")
            cases = self.CASES + [(["--rds", garbage], "--rds: ")]
            for name, base in self.TOOLS.items():
                for extra, msg in cases:
                    args = ["--rds", RDS, "--start", "07:00", "--duration", "60"] + base + extra
                    if name != "benchmark":
                        args += ["--out", os.path.join(d, "out")]
                    r = self.tool(name, *args)
                    self.assertEqual(r.returncode, 2, (name, extra, r.stderr))
                    lines = r.stderr.strip().splitlines()
                    self.assertEqual(len(lines), 1, (name, extra, r.stderr))
                    self.assertTrue(lines[0].startswith(name + ": "), (name, lines))
                    self.assertIn(msg, r.stderr, (name, extra))
                self.assertFalse(os.path.exists(os.path.join(d, "out")), name)   # refused before writing anything

    def test_start_with_seconds(self):
        # the file's first bin is 06:00:30 local: HH:MM:SS names it (the study's default window,
        # which the other tools could not start at with HH:MM); 07:00:15 is 59 min 45 s later
        from middleway_sumo.core import args
        from middleway_sumo.core import corridor as C
        rds = C.load_rds(RDS)
        first, last = rds.times_unix[0], rds.times_unix[-1]
        self.assertEqual(args.window(rds, "06:00:30"), (first, last - first))
        self.assertEqual(args.window(rds, "07:00:15", 60.0), (first + 3585.0, 60.0))
        self.assertEqual(args.window(rds, "07:00", 60.0), args.window(rds, "07:00:00", 60.0))

    def test_collisions_time_to_teleport(self):
        # SUMO reads any negative value as "never"; the tool accepts -1 only, so a typo such as
        # -300 for 300 is refused instead of switching teleports off
        with tempfile.TemporaryDirectory() as d:
            for v in ("0", "-300", "nan", "inf"):
                r = self.tool("collisions", "--rds", RDS, "--out", os.path.join(d, "out"), "--time-to-teleport=" + v)
                self.assertEqual(r.returncode, 2, (v, r.stderr))
                self.assertEqual(r.stderr.strip(), "collisions: --time-to-teleport %s: must be -1 (never) or finite "
                                                   "and > 0 s" % v)
            self.assertFalse(os.path.exists(os.path.join(d, "out")))

    def test_collisions_takes_the_study_variant(self):
        # collisions reruns a study run, so it takes the study's design variants: refused as the
        # study refuses them, and applied (t_min 1 s: a larger safe set, so at p = 1 the barrier
        # decides less of the time than with the car's 2 s, as in DesignVariant)
        import re
        with tempfile.TemporaryDirectory() as d:
            r = self.tool("collisions", "--rds", RDS, "--out", os.path.join(d, "bad"),
                          "--controller-param", "driver/lc_assertive=0")
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(r.stderr.strip(), "collisions: --controller-param: driver/lc_assertive = 0 outside [0.1, 10]")
            cbf = {}
            for name, extra in (("own", []), ("t_min_1", ["--controller-param", "speed_controller/cbf_t_min_s=1"])):
                r = self.tool("collisions", "--rds", RDS, "--out", os.path.join(d, name), "--penetration", "1",
                              "--start", "07:00", "--duration", "20", "--mm-hi", "61", "--mm-lo", "59", *extra)
                self.assertEqual(r.returncode, 0, r.stderr[-2000:])
                cbf[name] = float(re.search(r"share_mode_cbf ([0-9.]+)", r.stdout).group(1))
        self.assertLess(cbf["t_min_1"], cbf["own"], cbf)

    def test_station_fit_needs_more_than_the_warmup(self):
        # its RMSE leaves out the first 10 bins of 30 s: a shorter window would compare nothing
        with tempfile.TemporaryDirectory() as d:
            r = self.tool("station_fit", "--rds", RDS, "--start", "07:00", "--duration", "320", "--out", d)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr.strip(), "station_fit: --duration 320: the comparison leaves out the first "
                                           "300 s (warm-up): need at least 330 s")

    def test_earlier_results_kept(self):
        with tempfile.TemporaryDirectory() as d:
            for name, base, old in (("collisions", ["--rds", RDS], "collisions.csv"),
                                    ("station_fit", ["--rds", RDS], "time_space.png"),
                                    ("string_scenario", ["--variant", "ahead"], "string_ahead.csv"),
                                    ("plot_study", [os.path.join(d, "results.csv")], "study.png")):
                out = os.path.join(d, name)
                os.makedirs(out)
                with open(os.path.join(out, old), "w") as f:
                    f.write("a user's result\n")
                r = self.tool(name, *base, "--out", out)
                self.assertEqual(r.returncode, 2, (name, r.stderr))
                self.assertEqual(r.stderr.strip(), "%s: --out %s: %s exists (add --force to replace it)" % (name, out, old))
                with open(os.path.join(out, old)) as f:
                    self.assertEqual(f.read(), "a user's result\n", name)
                self.assertEqual(os.listdir(out), [old], name)


class Interrupt(unittest.TestCase):
    """SIGTERM (kill's default) stops a sweep, serial or on Ray, with one line saying how far it
    got and exit 128 + 15; the row of the run that ended stays, and the same command resumes.
    Before, Ray's handler ended the driver with a stack dump and exit 1."""

    def interrupt_and_resume(self, workers):
        import signal
        import time
        with tempfile.TemporaryDirectory() as d:
            args = [sys.executable, STUDY] + WINDOW + ["--penetration", "0,1", "--style", "normal", "--seeds", "1",
                                                      "--out", d, "--workers", workers]
            proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            path = os.path.join(d, "results.csv")
            deadline = time.time() + 300
            while time.time() < deadline and proc.poll() is None:
                if os.path.exists(path) and len(rows(d)) == 1:
                    break
                time.sleep(0.2)
            self.assertIsNone(proc.poll(), "the sweep ended before the first run's row appeared")
            proc.send_signal(signal.SIGTERM)
            _, err = proc.communicate(timeout=120)
            self.assertEqual(proc.returncode, 128 + signal.SIGTERM, err[-2000:])
            self.assertIn("interrupted (SIGTERM): 1 of 2 runs done in %s; the same command resumes" % path, err)
            self.assertNotIn("logging.cc", err)
            got = rows(d)
            self.assertEqual([(r["penetration"], r["error"]) for r in got], [("0", "")])
            again = subprocess.run(args, capture_output=True, text=True, timeout=600)
            self.assertEqual(again.returncode, 0, again.stderr[-2000:])
            self.assertIn("1 runs already in", again.stderr)
            self.assertEqual([(r["penetration"], r["error"]) for r in rows(d)], [("0", ""), ("1", "")])

    def test_serial(self):
        self.interrupt_and_resume("0")

    def test_ray(self):
        self.interrupt_and_resume("1")

if __name__ == "__main__":
    unittest.main()


class StringOfControlledVehicles(unittest.TestCase):
    def test_string_reaches_the_posted_limit_once_fast_traffic_is_out_of_range(self):
        # "ahead" variant: the fast (31 m/s) traffic ahead pulls away; once no faster vehicle
        # has been in radar range for the 5 s window, v_pr is none and the law gives
        # v_des = v_gr (55 mph = 24.587 m/s) for every member; the ramp (-2 m/s^2) and P
        # bring v there within seconds. The front member (sport: v_des = 31 - 2 = 29 while
        # the traffic is in range) takes longest: 150 m at a closing speed of 2 m/s is 75 s.
        from middleway_sumo.core.string_scenario import run_string
        with tempfile.TemporaryDirectory() as work:
            trace, v_gr, collisions = run_string("sport", 4, 120.0, work, variant="ahead")
        self.assertAlmostEqual(v_gr, 55 * 0.44704, places=9)
        self.assertEqual(collisions, 0)
        for i, tr in trace.items():
            last = [r for r in tr if r[0] >= 110.0]
            self.assertTrue(last)
            for t, x, v, v_des, mode in last:
                self.assertAlmostEqual(v_des, v_gr, delta=1e-6, msg="member %d at t=%.1f" % (i + 1, t))
                self.assertLess(abs(v - v_gr), 0.5, "member %d at t=%.1f: v %.2f" % (i + 1, t, v))
        # while the traffic was in range the front member ran above the limit (Middleway)
        self.assertGreater(max(r[2] for r in trace[0] if 10.0 <= r[0] <= 40.0), v_gr + 1.0)


class MergeModes(unittest.TestCase):
    """Where a lane ends on a controlled vehicle's route (acceleration lane; the main edge before
    its own off-ramp) SUMO's checks are on (speed mode 31), elsewhere off (0); README
    "Collisions: who and why". Cases by hand from that rule, against the C++ rule the run uses
    (middleway_sumo.sumo_fleet.sumo_checks_wanted)."""

    def test_speed_mode_by_place(self):
        from middleway_sumo.core import env
        env.setup()
        from middleway_sumo.core import simulation as S
        from middleway_sumo.sumo_fleet import sumo_checks_wanted
        accel_edges = {"m1"}            # m1's lane 5 (model lane, 1 = leftmost) is an acceleration lane
        exit_edge = {"m3": "off60.460"}  # m3 ends at the off-ramp off60.460

        def wanted(road, lane, dest):
            return sumo_checks_wanted(accel_edges, exit_edge, 4, road, lane, dest)

        self.assertTrue(wanted("m1", 5, "m21"))           # on the acceleration lane
        self.assertFalse(wanted("m1", 4, "m21"))          # merged: the main lanes of the same edge
        self.assertTrue(wanted("m3", 2, "off60.460"))     # the edge before its own off-ramp, any lane
        self.assertFalse(wanted("m3", 4, "m21"))          # through traffic on that edge
        self.assertFalse(wanted("m4", 1, "off60.460"))    # past the exit edge
        self.assertFalse(wanted("m2", 5, "m21"))          # lane 5 where no acceleration lane is listed
        self.assertEqual((S.SPEED_MODE_MERGE, S.SPEED_MODE_BARRIER), (31, 0))


class RunRefusesBadParameters(unittest.TestCase):
    """The C++ run checks its own numbers before it starts SUMO (NaN, infinities, out of range:
    a ValueError naming the parameter) and the fleet's through middleway_sim's Fleet."""

    def test_refusals(self):
        import math
        from middleway_sumo.core import env
        env.setup()
        from middleway_sumo.core import simulation as S
        from middleway_sumo.sumo_fleet import Run
        ok = dict(sumo_args=["sumo"], leftmost_lane="none", drive_mode=0, set_speed_mps=S.SET_SPEED_MPS,
                  step_s=S.STEP_S, radar_period_s=S.RADAR_PERIOD_S, min_gap_m=S.MIN_GAP_M,
                  paper_rule_tol_mps=S.PAPER_RULE_TOL_MPS, hard_brake_mps2=S.HARD_BRAKE_MPS2,
                  headway_min_speed_mps=S.HEADWAY_MIN_SPEED_MPS, lead_range_m=250.0,
                  follower_range_m=S.FOLLOWER_RANGE_M)
        bad = [("lead_range_m", math.nan), ("lead_range_m", math.inf), ("lead_range_m", 0.0),
               ("follower_range_m", -math.inf), ("follower_range_m", 2000.0), ("main_lanes", 0),
               ("speed_mode_barrier", 64), ("speed_mode_merge", -1), ("step_s", math.nan),
               ("set_speed_mps", math.inf), ("driver_reaction_s", -1.0), ("yield_range_m", math.nan),
               ("yield_range_m", math.inf), ("yield_range_m", -1.0)]
        for name, value in bad:
            with self.assertRaises(ValueError, msg="%s = %r" % (name, value)) as cm:
                Run(**dict(ok, **{name: value}))
            self.assertIn(name, str(cm.exception))
        # a design variant of the pipeline: refused by name, out of the documented range
        # (cbf_t_min_s in [0.5, 5] s) or unknown, before SUMO starts
        for params, msg in (({"speed_controller/cbf_t_min_s": 0.4}, "cbf_t_min_s"),
                            ({"speed_controller/cbf_t_min_s": math.nan}, "cbf_t_min_s"),
                            ({"speed_controller/no_such_param": 1.0}, "unknown parameter speed_controller/no_such_param")):
            with self.assertRaises(ValueError, msg=str(params)) as cm:
                Run(**dict(ok, controller_params=params))
            self.assertIn(msg, str(cm.exception))
        # the ramp drivers' switch: finite lane-change parameters, and a vType with them; the
        # capacity drop: time gaps in [0.1, 10] s, an interval of at least 1 s, and only with the edges
        # they hold on
        for extra, msg in (({"ramp_type_id": "r", "merged_lc_params": {"lcAssertive": math.nan}},
                            "merged_lc_params/lcAssertive"),
                           ({"ramp_type_id": "r", "merged_lc_params": {"lcAssertive": math.inf}},
                            "merged_lc_params/lcAssertive"),
                           ({"ramp_type_id": "r"}, "ramp_type_id, merged_lc_params: give both or neither"),
                           ({"merged_lc_params": {"lcAssertive": 1.0}}, "give both or neither"),
                           ({"head_edges": ["m1"], "head_tau_s": [math.nan]}, "head_tau_s[0]"),
                           ({"head_edges": ["m1"], "head_tau_s": [1.7, math.inf]}, "head_tau_s[1]"),
                           ({"head_edges": ["m1"], "head_tau_s": [None, 0.0]}, "head_tau_s[1]"),
                           ({"head_edges": ["m1"], "head_tau_s": [11.0]}, "head_tau_s[0]"),
                           ({"head_edges": ["m1"], "head_tau_s": []}, "head_edges without head_tau_s"),
                           ({"head_edges": ["m1"], "head_tau_s": [1.7], "head_interval_s": math.nan},
                            "head_interval_s"),
                           ({"head_edges": ["m1"], "head_tau_s": [1.7], "head_interval_s": 0.0}, "head_interval_s"),
                           ({"head_edges": ["m1"], "head_tau_s": [1.7], "head_interval_s": math.inf},
                            "head_interval_s"),
                           ({"head_tau_s": [1.7]}, "head_tau_s without head_edges")):
            with self.assertRaises(ValueError, msg=str(extra)) as cm:
                Run(**dict(ok, **extra))
            self.assertIn(msg, str(cm.exception))

    def test_run_config_refusals(self):
        # simulation.run checks the RunConfig numbers the tools do not see (a caller from Python)
        # before it writes a network or starts SUMO; SUMO reads any negative time-to-teleport as
        # "never", so only -1 may mean that
        import math
        from middleway_sumo.core import simulation as S
        with tempfile.TemporaryDirectory() as d:
            work = os.path.join(d, "work")
            for bad in (0.0, -300.0, math.nan, math.inf):
                cfg = S.RunConfig(rds=RDS, gantries=paths.gantries_csv(), schedule=os.path.join(d, "none.csv"),
                                  penetration=0.1, style="normal", seed=1, work_dir=work, time_to_teleport_s=bad)
                with self.assertRaises(ValueError, msg=bad) as cm:
                    S.run(cfg)
                self.assertIn("time_to_teleport_s", str(cm.exception))
            self.assertFalse(os.path.exists(work))


class RadarSeed(unittest.TestCase):
    """A controlled vehicle's radar seed is CRC-32 of "<seed>/<id>" (README), computed in C++ by
    zlib; here against a bitwise CRC-32 (reflected polynomial 0xEDB88320, init and final xor
    0xFFFFFFFF, the standard's definition) written out in the test."""

    @staticmethod
    def crc32(data):
        c = 0xFFFFFFFF
        for byte in data:
            c ^= byte
            for _ in range(8):
                c = (c >> 1) ^ (0xEDB88320 if c & 1 else 0)
        return c ^ 0xFFFFFFFF

    def test_seed_is_crc32(self):
        from middleway_sumo.core import env
        env.setup()
        from middleway_sumo.sumo_fleet import radar_seed
        self.assertEqual(self.crc32(b"123456789"), 0xCBF43926)   # the standard's check value
        for seed, vid in ((1, "s0"), (7, "c_3_m21_12"), (123456, "i_1_off65.765_1")):
            self.assertEqual(radar_seed(seed, vid), self.crc32(("%d/%s" % (seed, vid)).encode()))


class PlotSeries(unittest.TestCase):
    """plot_study's lines (study.series): the mean over seeds with the bar to the lowest and
    highest seed, and the humans-only p = 0 runs at the start of every style's line however the
    sweep ran them (once, or once per style). Expected values by hand."""

    @staticmethod
    def row(p, style, seed, v, error=""):
        return {"penetration": str(p), "style": style, "seed": str(seed), "mean_speed_mps": str(v), "error": error}

    def test_p0_once_starts_every_line(self):
        from middleway_sumo.core.study import series
        rows = [self.row(0, "normal", 1, 10.0), self.row(0, "normal", 2, 13.0),
                self.row(0.1, "sport", 1, 8.0), self.row(0.1, "sport", 2, 9.0), self.row(0.1, "normal", 1, 7.0),
                self.row(0.1, "normal", 2, 99.0, error="boom"), self.row(0.5, "sport", 1, "nan")]
        s = series(rows, "mean_speed_mps")
        self.assertEqual(sorted(s), ["normal", "sport"])
        ps, ys, lo, hi = s["sport"]
        self.assertEqual(ps, [0.0, 0.1])
        for got, want in zip(ys + lo + hi, [11.5, 8.5, 1.5, 0.5, 1.5, 0.5]):
            self.assertAlmostEqual(got, want, places=12)
        self.assertEqual(s["normal"][0], [0.0, 0.1])
        self.assertAlmostEqual(s["normal"][1][1], 7.0, places=12)   # the failed seed 2 left out

    def test_p0_per_style_gives_the_same_lines(self):
        from middleway_sumo.core.study import series
        rows = [self.row(0, st, seed, v) for st in ("sport", "normal", "eco") for seed, v in ((1, 10.0), (2, 13.0))]
        for st, (ps, ys, lo, hi) in series(rows, "mean_speed_mps").items():
            self.assertEqual((ps, ys, lo, hi), ([0.0], [11.5], [1.5], [1.5]), st)


class ReferenceRoad(unittest.TestCase):
    """The benchmark's reference (core/reference_road.py) is the road the issue describes: one
    26.5 km edge of 4 lanes, and SUMO inserts its flow as given (in 60 s at 7650/h: 127.5
    vehicles, none of which can leave a 26.5 km road yet). Its stepper counts the vehicles as
    SUMO's own summary output does, and stepping it in turns gives the run it gives at once."""

    def setUp(self):
        from middleway_sumo.core import env
        from middleway_sumo.ros import paths
        env.setup()
        self.stepper, self.netconvert = paths.reference_road_stepper(), env.sumo_binary("netconvert")

    def test_the_issues_road_and_its_flow(self):
        import xml.etree.ElementTree as ET
        from middleway_sumo.core import reference_road as R
        with tempfile.TemporaryDirectory() as d:
            got = R.run(self.stepper, self.netconvert, d, 60.0, 0.1)
            edges = [e for e in ET.parse(os.path.join(d, "ref.net.xml")).getroot().iter("edge")
                     if e.get("function") != "internal"]
        self.assertEqual([e.get("id") for e in edges], ["road"])
        lanes = edges[0].findall("lane")
        self.assertEqual(len(lanes), 4)
        for lane in lanes:
            self.assertAlmostEqual(float(lane.get("length")), 26500.0, delta=1.0)
        self.assertEqual(got["steps"], 600)
        self.assertAlmostEqual(got["time_s"], 60.0, places=6)
        self.assertLessEqual(abs(got["peak_vehicles"] - 7650 * 60 / 3600.0), 1.0, got)
        self.assertGreater(got["cpu_s"], 0.0)

    def test_vehicles_counted_as_sumos_summary_counts_them(self):
        # on a 2 km road, where vehicles leave from the 70th second on
        import xml.etree.ElementTree as ET
        from middleway_sumo.core import env, reference_road as R
        with tempfile.TemporaryDirectory() as d:
            got = R.run(self.stepper, self.netconvert, d, 150.0, 0.1, length_m=2000.0)
            summary = os.path.join(d, "summary.xml")
            r = subprocess.run([env.sumo_binary("sumo"), "-n", os.path.join(d, "ref.net.xml"),
                                "-r", os.path.join(d, "ref.rou.xml"), "--step-length", "0.1", "--begin", "0",
                                "--end", "150", "--no-step-log", "true", "--summary-output", summary],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            steps = list(ET.parse(summary).getroot().iter("step"))
            running = [int(s.get("running")) for s in steps]
        self.assertGreater(int(steps[-1].get("arrived")), 50)  # the premise: vehicles left
        self.assertEqual(got["steps"], len(running))
        self.assertEqual(got["vehicle_steps"], sum(running))
        self.assertEqual(got["peak_vehicles"], max(running))

    def test_in_turns_as_at_once(self):
        from middleway_sumo.core import reference_road as R
        with tempfile.TemporaryDirectory() as d:
            once = R.run(self.stepper, self.netconvert, d, 90.0, 0.1)
        with tempfile.TemporaryDirectory() as d, R.Stepper(self.stepper, self.netconvert, d, 90.0, 0.1) as s:
            turns = [s.advance(t) for t in (30.0, 60.0, 90.0)]
        self.assertEqual([t["steps"] for t in turns], [300, 600, 900])
        self.assertLess(turns[0]["vehicle_steps"], turns[1]["vehicle_steps"])
        self.assertLess(turns[0]["cpu_s"], turns[2]["cpu_s"])
        for k in ("steps", "vehicle_steps", "peak_vehicles"):
            self.assertEqual(turns[-1][k], once[k], k)

    def test_a_bad_request_is_an_error_naming_it(self):
        from middleway_sumo.core import reference_road as R
        with tempfile.TemporaryDirectory() as d, R.Stepper(self.stepper, self.netconvert, d, 30.0, 0.1) as s:
            with self.assertRaisesRegex(RuntimeError, "reference_road_stepper failed: .*not a simulated time: 'nan'"):
                s.advance(float("nan"))
