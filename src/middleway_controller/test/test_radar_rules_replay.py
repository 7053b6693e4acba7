#!/usr/bin/python3
"""Checks the pipeline's reaction to bags/controller_radar_rules.bag against the laws.

Scenario (bags/controller_make_bags.py, seconds after T0 = 1000 s): engaged in the corridor,
VSL 55 mph = 24.587 m/s, ego 24 m/s, sport mode; from 2 s one valid vehicle at 30 m/s, and
throughout four fast (+15 m/s) tracks the validity rule must reject (VALID clear with low
score, 230 m ahead, 20 m to the side, 0.4 m ahead); eco from 15 s; no ego speed 20-21 s.
"""
import sys
import time
import unittest

import rospy
import rostest
from can_to_ros.msg import AccelCommand
from gps2vsl.msg import VslState
from middleway_controller.msg import MiddlewayState
from middleway_controller.msg import MiddlewayState as M

T0 = 1000.0
KP = 0.8
V_LIMIT = 55 * VslState.MPS_PER_MPH
V_EGO = 24.0
RADAR_PERIOD_S = 0.05
FIRST_DETECTION_S = 2.0
HUNDREDTH_DETECTION_S = FIRST_DETECTION_S + 99 * RADAR_PERIOD_S  # 6.95 s: 100 detections = 1 track for 5 s
END_S = 29.8


class RadarRulesReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_radar_rules_replay")
        cls.states, cls.commands = [], []
        rospy.Subscriber("/middleway/state", MiddlewayState, cls.states.append, queue_size=1000)
        rospy.Subscriber("/car/cruise/accel_cmd", AccelCommand, cls.commands.append, queue_size=1000)
        start = time.time()
        while time.time() - start < 80.0 and rospy.get_rostime().to_sec() < T0 + END_S:
            time.sleep(0.1)
        time.sleep(0.5)

    def t(self, s):
        return s.header.stamp.to_sec() - T0

    def window(self, a, b):
        out = [s for s in self.states if a <= self.t(s) <= b]
        self.assertGreater(len(out), 10, "no states between %.1f and %.1f s" % (a, b))
        return out

    def test_mode_sequence(self):
        # from 0.5 s: at the very start the first ego speeds may come before the first cruise
        # and VSL messages (Disengaged, Normal for a cycle), as the bag orders topics by name
        seq = []
        for s in self.states:
            if self.t(s) < 0.5:
                continue
            if not seq or seq[-1] != s.mode:
                seq.append(s.mode)
        self.assertEqual(seq, [M.MODE_VSL, M.MODE_MIDDLEWAY, M.MODE_VSL, M.MODE_DISENGAGED, M.MODE_VSL])

    def test_v_pr_needs_100_detections_of_the_one_valid_track(self):
        cycles = [s for s in self.states if not s.stale_ego and 0.5 <= self.t(s) < 20.0]
        before = [s for s in cycles if self.t(s) < HUNDREDTH_DETECTION_S - 1e-6]
        self.assertGreater(len(before), 200)
        for s in before:
            self.assertFalse(s.v_pr_valid)
            self.assertEqual(s.v_pr_mps, 0.0)
            self.assertLess(s.num_observations, 100)
            self.assertEqual(s.mode, MiddlewayState.MODE_VSL)
            self.assertAlmostEqual(s.v_des_mps, V_LIMIT, places=9)
        valid = [s for s in cycles if s.v_pr_valid]
        self.assertEqual(min(s.num_observations for s in valid), 100)
        self.assertGreaterEqual(min(self.t(s) for s in valid), HUNDREDTH_DETECTION_S - 1e-6)
        self.assertLess(min(self.t(s) for s in valid), HUNDREDTH_DETECTION_S + 0.1)

    def test_clutter_is_never_counted(self):
        for s in self.window(7.5, 14.9):
            # only the 30 m/s vehicle: any of the +15 m/s clutter tracks would raise the mean
            self.assertAlmostEqual(s.v_pr_mps, 30.0, places=9)
            self.assertEqual(s.num_observations, 100)  # one track, 5 s at 20 Hz

    def test_sport_offset_then_eco_offset(self):
        for s in self.window(7.5, 14.9):
            self.assertEqual(s.mode, MiddlewayState.MODE_MIDDLEWAY)
            self.assertAlmostEqual(s.v_offset_mps, 2.0)
            self.assertAlmostEqual(s.v_des_mps, 30.0 - 2.0, places=9)
        for s in self.window(9.6, 14.9):  # ramp 24.587 -> 28 at +1.5 m/s^2 done by ~9.3 s
            self.assertAlmostEqual(s.u_mps2, 1.5, places=9)  # 0.8 (28 - 24) = 3.2, nominal clamp 1.5
        for s in self.window(15.1, 19.9):
            self.assertEqual(s.mode, MiddlewayState.MODE_VSL)
            self.assertAlmostEqual(s.v_offset_mps, 6.0)
            self.assertAlmostEqual(s.v_des_mps, V_LIMIT, places=9)  # 30 - 6 = 24 < 24.587
        for s in self.window(17.0, 19.9):  # ramp 28 -> 24.587 at -2 m/s^2 done by ~16.7 s
            self.assertAlmostEqual(s.u_mps2, KP * (V_LIMIT - V_EGO), places=6)

    def test_stale_ego_then_ramp_restarts_from_the_current_speed(self):
        gap = [s for s in self.states if 20.25 <= self.t(s) < 20.95]
        self.assertGreater(len(gap), 3)
        for s in gap:
            self.assertTrue(s.stale_ego)
            self.assertFalse(s.command_published)
        self.assertEqual([c for c in self.commands if 20.001 < c.header.stamp.to_sec() - T0 < 20.999], [])
        after = [s for s in self.states if self.t(s) >= 20.999 and not s.stale_ego]
        self.assertGreater(len(after), 100)
        first = after[0]
        self.assertAlmostEqual(self.t(first), 21.0, places=6)
        self.assertAlmostEqual(first.v_ramp_mps, first.v_ego_mps, places=9)
        self.assertEqual(first.u_mps2, 0.0)  # the limiter restarts from 0 on engagement


if __name__ == "__main__":
    rostest.rosrun("middleway_controller", "controller_radar_rules_replay", RadarRulesReplay, sys.argv)
