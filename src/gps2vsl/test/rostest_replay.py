#!/usr/bin/env python3
"""rostest: the derived I-24 track through gps2vsl gives the right gantries and limits."""
import csv
import math
import sys
import time
import unittest

import rospy
import rostest
from gps2vsl.msg import VslState
from std_msgs.msg import Bool, Float64, Int32

# Bag timeline (bags/README.md): westbound until the turn at 1201.4 s, eastbound from 1211.4 s.
TURN_S, EAST_S, END_S = 1201.4, 1211.4, 2160.8
TRACK_MM = (53.30, 71.00)


class Replay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("rostest_replay")
        cls.states = []  # (ros time s, msg)
        cls.deployed = {"set_speed": 0, "latest_gantry": 0, "in_i24": 0}
        rospy.Subscriber("/vsl/state", VslState, lambda m: cls.states.append((rospy.get_time(), m)), queue_size=500)
        for name, typ in (("set_speed", Float64), ("latest_gantry", Int32), ("in_i24", Bool)):
            rospy.Subscriber("/vsl/" + name, typ, lambda m, n=name: cls.deployed.__setitem__(n, cls.deployed[n] + 1))
        deadline = time.monotonic() + 240.0
        while rospy.get_time() < END_S - 1.0 and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.2)
        cls.gantries = {}
        for r in csv.DictReader(open(rospy.get_param("~gantries"))):
            cls.gantries[int(r["vsl_id"])] = (r["direction"], float(r["mile_marker"]))
        cls.schedule = {}
        for r in csv.DictReader(open(rospy.get_param("~schedule"))):
            cls.schedule.setdefault(int(r["gantry_id"]), []).append((float(r["time_s"]), int(r["mph"])))
        cls.staleness_s = rospy.get_param("~staleness_s")

    def expected(self, direction):
        # Westbound the car ends at MM 53.30, so a gantry down to 0.15 mile beyond it comes in
        # range; eastbound it starts there, so only gantries ahead of it. The polygon ends at
        # MM 70.54.
        turn_mm, _ = TRACK_MM
        lo = turn_mm - 0.15 if direction == "w" else turn_mm
        ids = [(mm, g) for g, (d, mm) in self.gantries.items() if d == direction and lo <= mm <= 70.54]
        ids.sort(reverse=(direction == "w"))
        return [g for _, g in ids]

    def sequence(self, t_from, t_to):
        seq = []
        for t, m in self.states:
            if t_from <= t < t_to and m.gantry_id != -1 and (not seq or seq[-1] != m.gantry_id):
                seq.append(m.gantry_id)
        return seq

    def test_replay_covered_the_bag(self):
        self.assertGreater(len(self.states), 0, "no /vsl/state received")
        self.assertGreater(self.states[-1][0], END_S - 5.0, "replay did not reach the end of the bag")
        # 5 Hz on sim time over ~2060 s of bag.
        n = sum(1 for t, _ in self.states if 110.0 <= t < 2150.0)
        self.assertAlmostEqual(n / 2040.0, 5.0, delta=0.5)

    def test_westbound_gantries_in_order(self):
        want = self.expected("w")
        self.assertEqual(len(want), 34)
        self.assertEqual(self.sequence(0, TURN_S), want)
        for t, m in self.states:
            if t < TURN_S and m.gantry_id != -1:
                self.assertEqual(m.direction, VslState.DIRECTION_WEST)

    def test_eastbound_gantries_in_order(self):
        want = self.expected("e")  # gantry 1 (MM 53.17) is behind the turn at MM 53.30
        self.assertEqual(len(want), 32)
        self.assertEqual(self.sequence(EAST_S + 5.0, END_S + 10), want)

    def test_posted_limits_follow_the_schedule(self):
        checked = 0
        for t, m in self.states:
            if not m.valid:
                continue
            rows = self.schedule[m.gantry_id]
            # Any value in effect within the staleness window before now is acceptable.
            allowed = {mph for (ts, mph) in rows if ts <= t} and {
                mph for i, (ts, mph) in enumerate(rows)
                if ts <= t and (i + 1 == len(rows) or rows[i + 1][0] >= t - self.staleness_s - 1.0)}
            self.assertIn(int(m.posted_limit_mph), allowed, f"t={t:.1f} gantry {m.gantry_id}")
            self.assertAlmostEqual(m.posted_limit_mps, m.posted_limit_mph * VslState.MPS_PER_MPH, places=9)
            self.assertGreaterEqual(m.age_s, 0.0)
            self.assertLessEqual(m.age_s, self.staleness_s)
            self.assertEqual(m.invalid_reason, "")
            checked += 1
        self.assertGreater(checked, 1000)

    def test_valid_whenever_a_gantry_is_selected(self):
        with_gantry = [m for t, m in self.states if m.gantry_id != -1 and t > 110.0]
        valid = sum(1 for m in with_gantry if m.valid)
        self.assertGreater(valid / len(with_gantry), 0.97, f"{valid}/{len(with_gantry)} valid")

    def test_outside_corridor_nothing(self):
        outside = [m for t, m in self.states if not m.in_corridor and t > 103.0 and "GPS" not in m.invalid_reason]
        self.assertGreater(len(outside), 10)  # MM 71.00-70.55 at both ends
        for m in outside:
            self.assertEqual(m.gantry_id, -1)
            self.assertFalse(m.valid)
            self.assertTrue(math.isnan(m.vehicle_mile_marker))
            self.assertEqual(m.invalid_reason, "outside corridor")

    def test_deployed_topic_names_published(self):
        for name, n in self.deployed.items():
            self.assertGreater(n, 100, name)


if __name__ == "__main__":
    rostest.rosrun("gps2vsl", "gps2vsl_replay", Replay, sys.argv)
