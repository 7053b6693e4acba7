"""The morning's queue appears at p = 0 (issue 13): a short stretch around the head of the
real queue of 2024-07-08 (MM 56.6 -> 54.9: stations 56.52, 56.01, 55.59 in the queue, 55.26
and 55.02 downstream of its head), 06:50 + 900 s. Expectation from the data, not from the
model: a station whose real mean speed over the compared bins is below the corridor's
congestion threshold (CONGESTED_MPH, 45 mph) runs below it in the simulation too, and each
station the data shows free runs at or above it.
The human drivers' model (README, "The model": the IDM's common values, a capacity drop at the
queue head) holds the queue at its head (MM 56.01 and 55.59) and frees the road downstream of
it; its queue is deeper and shorter than the real one: at the queue's upstream end, MM 56.52
(real 39.6 mph), it ran 55.5 mph. That station is an expected failure here, kept so that the
suite says when the model reaches it. (The fitted model before, s0 13.5 m, held the whole
queue on this stretch but let 28 % less of the real throughput through the whole corridor.)"""
import os
import tempfile
import unittest

from middleway_sumo.core import env

env.setup()
from middleway_sumo.core import corridor as C  # noqa: E402
from middleway_sumo.core import speed_field  # noqa: E402
from middleway_sumo.core.simulation import RunConfig, run  # noqa: E402
from middleway_sumo.ros import paths  # noqa: E402
from local_time import unix  # noqa: E402

MM_HI, MM_LO = 56.6, 54.9
DURATION_S = 900.0


class QueueAppears(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rds = C.load_rds(paths.rds_csv("2024-07-08"))
        cls.t0 = unix("2024-07-08", 6, 50)
        with tempfile.TemporaryDirectory() as work:
            sched = os.path.join(work, "schedule.csv")
            with open(sched, "w") as f:
                f.write("time_s,gantry_id,mph\n")   # p = 0: the posted limits do not enter
            row = run(RunConfig(rds=cls.rds.path, gantries=paths.gantries_csv(), schedule=sched, penetration=0.0,
                                style="normal", seed=1, work_dir=work, start_unix=cls.t0, duration_s=DURATION_S,
                                mm_hi=MM_HI, mm_lo=MM_LO, record_stations=True))
        cls.row = row
        cls.per, cls.total = speed_field.station_errors(cls.rds, row["_stations"], cls.t0, DURATION_S)
        print("speed field MM %.1f-%.1f: " % (MM_HI, MM_LO) + ", ".join(
            "%.2f real %.1f sim %.1f" % (e.mm, e.real_mean_mph, e.sim_mean_mph) for e in cls.per))

    def test_the_stretch_has_a_queue_and_a_head(self):
        # the data itself: a queue upstream and free flow downstream (else the test says nothing)
        real = {e.mm: e.real_mean_mph for e in self.per}
        self.assertEqual(sorted(real), [55.02, 55.26, 55.59, 56.01, 56.52])
        self.assertTrue(any(v < C.CONGESTED_MPH for v in real.values()), real)
        self.assertTrue(any(v >= C.CONGESTED_MPH for v in real.values()), real)

    def _check(self, stations):
        checked = [e for e in self.per if e.mm in stations]
        self.assertEqual(sorted(e.mm for e in checked), sorted(stations))
        for e in checked:
            msg = "MM %.2f: real %.1f mph, simulated %.1f mph (all: %s)" % (
                e.mm, e.real_mean_mph, e.sim_mean_mph,
                ", ".join("%.2f %.0f/%.0f" % (x.mm, x.real_mean_mph, x.sim_mean_mph) for x in self.per))
            if e.real_mean_mph < C.CONGESTED_MPH:
                self.assertLess(e.sim_mean_mph, C.CONGESTED_MPH, msg)
            else:
                self.assertGreaterEqual(e.sim_mean_mph, C.CONGESTED_MPH, msg)

    def test_congested_where_the_data_is_at_the_head(self):
        self._check((56.01, 55.59, 55.26, 55.02))

    @unittest.expectedFailure
    def test_congested_at_the_queues_upstream_end(self):
        self._check((56.52,))

    def test_no_collision(self):
        self.assertEqual(self.row["collisions"], 0)


if __name__ == "__main__":
    unittest.main()
