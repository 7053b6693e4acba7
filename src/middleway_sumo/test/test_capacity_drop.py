"""The capacity drop at the window's queue head (README, "The model"): the human drivers on the
main edges between the head's two stations drive with the time gap whose IDM equilibrium
capacity is the measured queue discharge. Expectations from outside the code under test:
- the fitted time gap against the IDM's equilibrium flow written out here and maximised with
  scipy (not corridor.idm_capacity_veh_s's grid): at that T the largest flow over the speeds
  equals the discharge flow;
- the stretch of the real queue's head on 2024-07-08 06:50 (MM 56.6 -> 54.9): the head is
  between stations 55.59 (33.4 mph, window mean) and 55.26 (47.3 mph), the data's own speeds;
- per interval of the whole morning: a drop while the station upstream of the head is
  congested and none once it runs free (the real queue clears at about 09:00), its discharge
  the flow past the head in that interval, both summed here from the CSV's lane columns;
- a run told three intervals' time gaps (one without a drop) gives each driver on the head
  the interval's time gap, and in the interval without a drop its own;
- read back from SUMO at 1 Hz during a run: every human driver on a head edge has that time
  gap, every one elsewhere on the main line the vType's 1.2 s, a controlled vehicle its vType's
  own (SUMO's default 1 s) wherever it is, and every vehicle keeps its vType."""
import dataclasses
import math
import os
import tempfile
import unittest

from middleway_sumo.core import env

env.setup()
from middleway_sumo.core import corridor as C  # noqa: E402
from middleway_sumo.core import network as N  # noqa: E402
from middleway_sumo.core import simulation as S  # noqa: E402
from middleway_sumo.core.simulation import RunConfig, run  # noqa: E402
from middleway_sumo.ros import paths  # noqa: E402
from local_time import unix  # noqa: E402

MM_HI, MM_LO = 56.6, 54.9
V0_MPS = 70 * 0.44704


def idm_flow_max_veh_s(tau_s, s0_m=2.5, length_m=4.8, delta=4.0):
    """max over v in (0, v0) of v / (l + (s0 + v T) / sqrt(1 - (v / v0)^delta))"""
    from scipy.optimize import minimize_scalar
    r = minimize_scalar(lambda v: -v / (length_m + (s0_m + v * tau_s) / math.sqrt(1.0 - (v / V0_MPS) ** delta)),
                        bounds=(0.1, V0_MPS - 1e-6), method="bounded", options={"xatol": 1e-9})
    return -r.fun


class HeadTimeGapFit(unittest.TestCase):
    def test_the_fitted_time_gap_carries_the_discharge(self):
        flows = (1400.0, None, 1640.0, 1900.0)
        hd = C.human_driver([None if q is None else q / 3600.0 for q in flows])
        self.assertEqual(len(hd.head_tau_s), 4)
        self.assertIsNone(hd.head_tau_s[1])   # an interval without a queue: no drop
        for veh_h, tau in zip(flows, hd.head_tau_s):
            if veh_h is None:
                continue
            self.assertGreater(tau, hd.tau_s)
            self.assertAlmostEqual(idm_flow_max_veh_s(tau) * 3600.0, veh_h, delta=1.0, msg=veh_h)
        self.assertGreater(hd.head_tau_s[0], hd.head_tau_s[2])   # less discharge, a longer gap
        # the rest of the road: the IDM's common values
        self.assertEqual((hd.tau_s, hd.min_gap_m, hd.delta), (1.2, 2.5, 4.0))

    def test_no_drop_where_the_road_carries_no_more(self):
        own = idm_flow_max_veh_s(1.2)   # about 2140 veh/h/lane
        hd = C.human_driver([(own * 3600.0 + 20.0) / 3600.0])
        self.assertEqual(hd.head_tau_s, (None,))
        self.assertFalse(hd.head_drop)

    def test_bad_discharge_refused(self):
        for bad in (math.nan, math.inf, 0.0, -0.1):
            with self.assertRaises(C.DataError, msg=bad):
                C.human_driver([1640.0 / 3600.0, bad])
        with self.assertRaises(C.DataError) as cm:   # needs a time gap above 10 s
            C.human_driver([100.0 / 3600.0])
        self.assertIn("100 veh/h/lane", str(cm.exception))


def csv_interval_means(path, mm, a, b):
    """(mean speed mph over the lanes and bins, mean flow veh/s per lane) of station mm over the
    bins in (a, b], summed from the RDS CSV's lane columns (rows with all four lanes only)."""
    import csv
    speeds, flows = [], []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if abs(float(r["milemarker"]) - mm) > 1e-6 or not (a < float(r["time_unix_fix"]) <= b):
                continue
            try:
                sp = [float(r["lane%d_speed" % i]) for i in range(1, 5)]
                vol = [float(r["lane%d_volume" % i]) for i in range(1, 5)]
            except ValueError:
                continue
            if all(0.0 < x <= 100.0 for x in sp):
                speeds.append(sum(sp) / 4.0)
                flows.append(sum(vol) / 4.0 / 30.0)
    return sum(speeds) / len(speeds), sum(flows) / len(flows)


class HeadDischargePerInterval(unittest.TestCase):
    """The whole morning of 2024-07-08 on the whole corridor, 06:00:30 + 14370 s: 16 intervals."""

    def test_a_drop_while_the_real_queue_stands_and_none_once_it_clears(self):
        rds = C.load_rds(paths.rds_csv("2024-07-08"))
        t0, dur = unix("2024-07-08", 6, 0) + 30.0, 14370.0
        stations = [mm for mm in rds.stations_mm if C.MM_END <= mm <= C.MM_START]
        self.assertEqual(C.queue_head(rds, t0, t0 + dur, stations), (55.59, 55.26))
        got = C.head_discharge_veh_s(rds, t0, t0 + dur, stations)
        self.assertEqual(len(got), 16)
        congested = []
        for i, q in enumerate(got):
            a, b = t0 + i * C.HEAD_INTERVAL_S, min(t0 + dur, t0 + (i + 1) * C.HEAD_INTERVAL_S)
            v_up, _ = csv_interval_means(rds.path, 55.59, a, b)
            _, q_down = csv_interval_means(rds.path, 55.26, a, b)
            congested.append(v_up < 45.0)
            if v_up < 45.0:
                self.assertAlmostEqual(q, q_down, delta=0.02 * q_down, msg="interval %d" % i)
            else:
                self.assertIsNone(q, "interval %d: MM 55.59 at %.1f mph" % (i, v_up))
        # the data's own morning: the queue stands at the head until about 09:00 local, then clears
        self.assertEqual(congested, [True] * 12 + [False] * 4)


class HeadTimeGapInTheRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rds = C.load_rds(paths.rds_csv("2024-07-08"))
        t0 = unix("2024-07-08", 6, 50)
        cls.samples = []   # (vid, vType, road, tau)

        def observe(sim, t_s):
            if round(t_s * 10) % 10:
                return
            for vid, (vtype, road, _, _, _, tau) in sim.vehicle_types("").items():
                cls.samples.append((vid, vtype, road, tau))

        with tempfile.TemporaryDirectory() as work:
            sched = os.path.join(work, "schedule.csv")
            with open(sched, "w") as f:
                f.write("time_s,gantry_id,mph\n")
            cls.row = run(RunConfig(rds=rds.path, gantries=paths.gantries_csv(), schedule=sched, penetration=0.2,
                                    style="normal", seed=1, work_dir=work, start_unix=t0, duration_s=120.0,
                                    mm_hi=MM_HI, mm_lo=MM_LO), observer=observe)
        cls.head, cls.head_edges = cls.row["_head"]
        cls.hd = cls.row["_human"]

    def test_the_head_is_the_datas(self):
        self.assertEqual(self.head, (55.59, 55.26))
        self.assertTrue(self.head_edges)
        self.assertEqual(len(self.hd.head_tau_s), 1)   # a 120 s window: one interval
        self.assertIsNotNone(self.hd.head_tau_s[0])

    def test_time_gaps_read_back(self):
        on_head = [s for s in self.samples if s[2] in self.head_edges]
        off_head = [s for s in self.samples if s[2].startswith("m") and s[2] not in self.head_edges]
        human = (N.HUMAN_VTYPE_ID, N.HUMAN_RAMP_VTYPE_ID)
        print("samples: %d on the head edges, %d elsewhere on the main line" % (len(on_head), len(off_head)))
        for where, got, want_human in (("head", on_head, self.hd.head_tau_s[0]), ("elsewhere", off_head, self.hd.tau_s)):
            self.assertGreater(len([s for s in got if s[1] in human]), 100, where)
            self.assertGreater(len([s for s in got if s[1] == N.CONTROLLED_VTYPE_ID]), 10, where)
            wrong = [s for s in got if abs(s[3] - (want_human if s[1] in human else 1.0)) > 1e-9]
            self.assertEqual(wrong[:5], [], "%s: %d samples with the wrong time gap" % (where, len(wrong)))
        self.assertEqual({s[1] for s in self.samples} - set(human) - {N.CONTROLLED_VTYPE_ID}, set())


def open_head_run(net, head_edges, head_tau_s, head_interval_s=C.HEAD_INTERVAL_S):
    """The run simulation.open_run starts on net (60 s at p = 0), with the head's edges and time
    gaps given here instead of the fitted ones."""
    net.head_edges = list(head_edges)
    net.human = dataclasses.replace(net.human, head_tau_s=tuple(head_tau_s), head_interval_s=head_interval_s)
    return S.open_run(S.sumo_command(net, 1, 60.0, S.TIME_TO_TELEPORT_S),
                      "%s_%d" % (net.main_edges[0], C.LANES - 1), 0, 1, net=net)


class HeadEdgesChecked(unittest.TestCase):
    def test_an_edge_not_in_the_network_is_refused(self):
        rds = C.load_rds(paths.rds_csv("2024-07-08"))
        t0 = unix("2024-07-08", 6, 50)
        with tempfile.TemporaryDirectory() as work:
            net = N.Network(rds, C.load_westbound_gantries(paths.gantries_csv()), MM_HI, MM_LO, t0, t0 + 60.0)
            net.write(work, 0.0)
            own = list(net.head_edges)
            open_head_run(net, own, [1.7]).close()   # the network's own edges start
            with self.assertRaises(ValueError) as cm:
                open_head_run(net, [own[0], "no_such_edge"], [1.7])
            self.assertIn("head_edges: edge 'no_such_edge' is not in the network", str(cm.exception))
            open_head_run(net, own, [1.7]).close()   # and the failed start left none open


class HeadTimeGapPerInterval(unittest.TestCase):
    def test_each_interval_its_time_gap_and_none_without_a_drop(self):
        rds = C.load_rds(paths.rds_csv("2024-07-08"))
        t0 = unix("2024-07-08", 6, 50)
        schedule, interval_s = [1.7, None, 2.3], 20.0
        samples = []   # (t, tau) of the human drivers on a head edge
        with tempfile.TemporaryDirectory() as work:
            net = N.Network(rds, C.load_westbound_gantries(paths.gantries_csv()), MM_HI, MM_LO, t0, t0 + 60.0)
            net.write(work, 0.0)
            sim = open_head_run(net, net.head_edges, schedule, interval_s)
            try:
                for _ in range(599):
                    t = sim.advance()
                    if round(t * 10) % 10 or round(t) % 20 == 0:
                        continue   # 1 Hz, away from the intervals' ends
                    for vid, (vtype, road, _, _, _, tau) in sim.vehicle_types("").items():
                        if road in net.head_edges and vtype in (N.HUMAN_VTYPE_ID, N.HUMAN_RAMP_VTYPE_ID):
                            samples.append((t, tau))
            finally:
                sim.close()
        for k, want in enumerate(schedule):
            got = [tau for t, tau in samples if k * interval_s < t < (k + 1) * interval_s]
            self.assertGreater(len(got), 50, "interval %d" % k)
            want = net.human.tau_s if want is None else want
            wrong = [tau for tau in got if abs(tau - want) > 1e-9]
            self.assertEqual(wrong[:5], [], "interval %d: %d of %d samples not at %g s" % (k, len(wrong), len(got), want))


if __name__ == "__main__":
    unittest.main()
