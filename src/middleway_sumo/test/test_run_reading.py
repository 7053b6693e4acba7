"""How the C++ run reads SUMO does not change what the controlled vehicles do. On a sample step
(the 1 Hz all-vehicle metrics) SumoFleetRun::control reads every vehicle's road and the radar
sees a vehicle when its road is one of visible_roads (the main line and its junctions); on the
other steps it reads only the controlled vehicles' roads and the radar's hidden vehicles are
those on the ramps' edges, from the edges' own vehicle lists (README "Cost"). The expectation
comes from the first rule, the road as SUMO names it: a run that takes the sample on every step
(so the first rule decides on every step) gives the same commands, modes and controlled-vehicle
metrics, exactly, as one that samples at 1 Hz. MM 58.5 -> 54.5 from 06:50 at p = 0.5: three
off-ramps (57.88, 57.52, 56.755) and three on-ramps (56.265, 55.8, 55.14)."""
import os
import tempfile
import unittest
from unittest import mock

from middleway_sumo.core import env

env.setup()
from middleway_sumo.core import args  # noqa: E402
from middleway_sumo.core import corridor as C  # noqa: E402
from middleway_sumo.core import simulation as S  # noqa: E402
from middleway_sumo.ros import paths  # noqa: E402

MM_HI, MM_LO = 58.5, 54.5
DURATION_S = 120.0
# the row's columns that only the controlled vehicles and the vehicles' trips decide (the
# others are the all-vehicle sample's, which sampling more often changes by design)
CONTROLLED_COLUMNS = ["controlled_vehicle_s", "share_mode_normal", "share_mode_vsl", "share_mode_middleway",
                      "share_mode_cbf", "share_paper_below", "share_paper_at", "share_paper_above",
                      "vsl_compliance_controlled", "mean_travel_time_s", "out_per_hour", "min_gap_m",
                      "min_time_headway_s", "collisions", "teleports", "fcw_events", "driver_takeovers",
                      "driver_share", "radar_lead_share", "hard_brakes_behind_controlled"]


def controlled_run(sample_period_s):
    """The row and every controlled vehicle-step (id, t, v, command u, mode) of the window."""
    steps = []

    def trace(vid, t_s, x_m, v_mps, st):
        steps.append((vid, round(t_s, 3), v_mps, st.u_mps2, int(st.mode)))

    rds = C.load_rds(paths.rds_csv("2024-07-08"))
    t0, _ = args.window(rds, "06:50", DURATION_S)   # the tools' own reading of a local time
    with tempfile.TemporaryDirectory() as work, mock.patch.object(S, "SAMPLE_PERIOD_S", sample_period_s):
        sched = os.path.join(work, "schedule.csv")
        with open(sched, "w") as f:
            f.write("time_s,gantry_id,mph\n")
        row = S.run(S.RunConfig(rds=rds.path, gantries=paths.gantries_csv(), schedule=sched,
                                penetration=0.5, style="normal", seed=1, work_dir=work,
                                start_unix=t0, duration_s=DURATION_S, mm_hi=MM_HI,
                                mm_lo=MM_LO), trace=trace)
    return row, steps


class ReadingDoesNotChangeTheRun(unittest.TestCase):
    def test_sampling_every_step_gives_the_same_controlled_run(self):
        row_1hz, steps_1hz = controlled_run(S.SAMPLE_PERIOD_S)
        row_all, steps_all = controlled_run(S.STEP_S)
        print("controlled vehicle-steps: %d; radar lead share %.4f" % (len(steps_1hz), row_1hz["radar_lead_share"]))
        self.assertGreater(len(steps_1hz), 20000)
        self.assertEqual(len(steps_all), len(steps_1hz))
        first = next((a, b) for a, b in zip(steps_1hz, steps_all) if a != b) if steps_1hz != steps_all else None
        self.assertIsNone(first, "first controlled vehicle-step that differs (1 Hz sample, every step)")
        for c in CONTROLLED_COLUMNS:
            self.assertEqual(repr(row_1hz[c]), repr(row_all[c]), c)
        # the sample itself did change: ten times as many all-vehicle samples
        self.assertNotEqual(row_1hz["mean_speed_mps"], row_all["mean_speed_mps"])


if __name__ == "__main__":
    unittest.main()
