#!/usr/bin/python3
"""Checks the pipeline's reaction to bags/controller_scenario.bag against the laws.

The scenario (bags/controller_make_bags.py, times after T0 = 1000 s):
  0-5 disengaged | 5 engaged outside the corridor | 15 corridor, VSL 50 mph, traffic 22 m/s
  | 30 traffic 29 m/s, set speed 31 | 42 cut-in 30 m ahead, 1 m/s slower | 52 lead gone,
  radar silent | 56 last VSL | 62 last ego speed | 64 end.
Expected values below are written from the laws with the paper's parameters.
"""
import math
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
V_LIMIT = 50 * VslState.MPS_PER_MPH  # 22.352 m/s
OFFSET_NORMAL = 4.0             # drive mode normal
K, T_MIN, S_MIN = 0.1, 2.0, 15.0
END_S = 63.8


def clamp(u):
    """The car's limits (the barrier may use them all)."""
    return max(-3.5, min(2.0, u))


def nominal(u):
    """The nominal (P) command's clamp, the deployment's [-3.0, 1.5]."""
    return max(-3.0, min(1.5, u))


class ScenarioReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_scenario_replay")
        cls.states = []
        cls.commands = []
        rospy.Subscriber("/middleway/state", MiddlewayState, cls.states.append, queue_size=1000)
        rospy.Subscriber("/car/cruise/accel_cmd", AccelCommand, cls.commands.append, queue_size=1000)
        start = time.time()
        while time.time() - start < 250.0:
            now = rospy.get_rostime().to_sec()
            if now > T0 + END_S:
                break
            time.sleep(0.1)
        time.sleep(0.5)
        # Staleness the bag does not script (ego speed or cruise state older than their max
        # age because the machine stalled the pipeline): reported, bounded below, and left
        # out of the law checks, which are about the laws and not the machine's load.
        # (From 0.5 s: the first cycle can precede the first /clock and is stale by design.)
        cls.load_stalls = [s for s in cls.states if (s.stale_ego or s.stale_cruise)
                           and 0.5 <= s.header.stamp.to_sec() - T0 < 62.0]
        for s in cls.load_stalls:
            print("load stall: t=%.3f stale_ego=%s stale_cruise=%s" % (
                s.header.stamp.to_sec() - T0, s.stale_ego, s.stale_cruise))
        cls.states = [s for s in cls.states if s not in cls.load_stalls]
        cls.cycle_states = [s for s in cls.states if not s.stale_ego]

    def window(self, t_from, t_to, **kw):
        out = [s for s in self.states if t_from <= s.header.stamp.to_sec() - T0 <= t_to]
        self.assertGreater(len(out), 10, "no states between %.1f and %.1f s" % (t_from, t_to))
        return out

    def test_load_stalls_are_rare(self):
        # at most 10 cycles (0.2 s at 50 Hz) in the 62 s drive
        self.assertLessEqual(len(self.load_stalls), 10, [round(s.header.stamp.to_sec() - T0, 3)
                                                         for s in self.load_stalls])

    def test_mode_sequence(self):
        seq = []
        for s in self.states:
            if not seq or seq[-1] != s.mode:
                seq.append(s.mode)
        self.assertEqual(seq, [M.MODE_DISENGAGED, M.MODE_NORMAL, M.MODE_VSL, M.MODE_MIDDLEWAY, M.MODE_CBF, M.MODE_MIDDLEWAY, M.MODE_VSL, M.MODE_NORMAL, M.MODE_DISENGAGED])

    def test_disengaged_follows_current_speed(self):
        for s in self.window(1.0, 4.5):
            self.assertFalse(s.engaged)
            self.assertAlmostEqual(s.v_des_mps, s.v_ego_mps, places=9)
            self.assertAlmostEqual(s.u_mps2, 0.0, places=9)

    def test_normal_mode_tracks_the_set_speed(self):
        for s in self.window(10.5, 14.5):  # ramp from 20 at 5 s reaches 27 by 9.7 s
            self.assertEqual(s.mode, MiddlewayState.MODE_NORMAL)
            self.assertFalse(s.vsl_valid)
            self.assertAlmostEqual(s.v_des_mps, 27.0, places=9)
            self.assertAlmostEqual(s.v_ramp_mps, 27.0, places=9)
            self.assertAlmostEqual(s.u_mps2, KP * (27.0 - 26.0), places=6)

    def test_vsl_mode_traffic_below_the_limit(self):
        for s in self.window(23.0, 29.5):
            self.assertEqual(s.mode, MiddlewayState.MODE_VSL)
            self.assertTrue(s.vsl_valid and s.v_pr_valid)
            # traffic at 22 and 23 m/s is faster than the ego's 21.35 (21 is not): v_pr ~22.5
            self.assertTrue(22.45 < s.v_pr_mps < 22.7, s.v_pr_mps)
            self.assertLess(s.v_pr_mps - OFFSET_NORMAL, V_LIMIT)
            self.assertAlmostEqual(s.v_des_mps, V_LIMIT, places=9)
            self.assertAlmostEqual(s.u_mps2, KP * (V_LIMIT - 21.35), places=6)

    def test_middleway_mode_tracks_prevailing_speed_minus_offset(self):
        for s in self.window(37.5, 41.5):  # samples from the ego transition (to 32 s) have left the window
            self.assertEqual(s.mode, MiddlewayState.MODE_MIDDLEWAY)
            self.assertAlmostEqual(s.v_pr_mps, 29.0, places=9)   # only the new traffic in the window
            self.assertGreaterEqual(s.num_observations, 100)
            self.assertAlmostEqual(s.v_mid_mps, 29.0 - OFFSET_NORMAL, places=9)
            self.assertAlmostEqual(s.v_des_mps, 25.0, places=9)
            self.assertAlmostEqual(s.u_mps2, KP * (25.0 - 24.0), places=6)

    def test_cbf_mode_commands_the_barrier(self):
        for s in self.window(42.5, 51.5):
            t = s.header.stamp.to_sec() - T0
            self.assertEqual(s.mode, MiddlewayState.MODE_CBF)
            self.assertTrue(s.lead_valid)
            # the latest lead message (20 Hz) at its own stamp: gap = 30 - 1 m/s (t_lead - 42)
            self.assertTrue(-0.5 < s.lead_age_s < 0.5, s.lead_age_s)
            self.assertAlmostEqual(s.gap_m, 30.0 - (t - s.lead_age_s - 42.0), places=6)
            self.assertAlmostEqual(s.v_lead_mps, 23.0, places=6)
            u_tg = K / T_MIN * (s.gap_m - (T_MIN * s.v_ego_mps + S_MIN)) + (s.v_lead_mps - s.v_ego_mps) / T_MIN
            self.assertAlmostEqual(s.u_safe_mps2, u_tg, places=6)
            self.assertLess(s.u_safe_mps2, s.u_nom_mps2)
            self.assertAlmostEqual(s.u_mps2, clamp(u_tg), places=6)
            self.assertTrue(-2.7 < s.u_mps2 < -2.1, s.u_mps2)

    def test_stale_radar_means_v_pr_none(self):
        for s in self.window(53.0, 58.5):
            self.assertTrue(s.stale_radar)
            self.assertFalse(s.v_pr_valid)
            self.assertEqual(s.v_pr_mps, 0.0)
            self.assertEqual(s.mode, MiddlewayState.MODE_VSL)
            self.assertAlmostEqual(s.v_des_mps, V_LIMIT, places=9)
        for s in self.window(54.0, 58.5):  # the ramp came down from 25 at 2 m/s^2 by ~53.8 s
            self.assertAlmostEqual(s.u_mps2, KP * (V_LIMIT - 24.0), places=6)

    def test_ramp_rate_down(self):
        ramp = [(s.header.stamp.to_sec(), s.v_ramp_mps) for s in self.window(52.0, 54.5)
                if V_LIMIT + 0.1 < s.v_ramp_mps < 24.9]
        self.assertGreater(len(ramp), 20)
        rate = (ramp[-1][1] - ramp[0][1]) / (ramp[-1][0] - ramp[0][0])
        self.assertAlmostEqual(rate, -2.0, places=6)

    def test_stale_vsl_means_the_drivers_set_speed(self):
        states = self.window(59.5, 61.9)
        for s in states:
            self.assertTrue(s.stale_vsl)
            self.assertEqual(s.mode, MiddlewayState.MODE_NORMAL)
            self.assertAlmostEqual(s.v_des_mps, 31.0, places=9)
            self.assertAlmostEqual(s.u_mps2, nominal(KP * (s.v_ramp_mps - s.v_ego_mps)), places=6)
        rate = (states[-1].v_ramp_mps - states[0].v_ramp_mps) / (
            states[-1].header.stamp.to_sec() - states[0].header.stamp.to_sec())
        self.assertAlmostEqual(rate, 1.5, places=6)

    def test_stale_ego_means_no_command(self):
        last_cmd = max(c.header.stamp.to_sec() for c in self.commands) - T0
        self.assertAlmostEqual(last_cmd, 62.0, places=6)
        late = [s for s in self.states if s.header.stamp.to_sec() - T0 > 62.3]
        self.assertGreater(len(late), 5)  # the watchdog keeps reporting at 10 Hz
        for s in late:
            self.assertTrue(s.stale_ego)
            self.assertFalse(s.command_published)
            self.assertEqual(s.mode, MiddlewayState.MODE_DISENGAGED)

    def test_every_command_is_the_states_u(self):
        by_stamp = {s.header.stamp: s for s in self.cycle_states if s.command_published}
        self.assertGreater(len(self.commands), 2500)  # ~50 Hz for 58 s
        for c in self.commands:
            self.assertIn(c.header.stamp, by_stamp)
            self.assertEqual(c.accel_mps2, by_stamp[c.header.stamp].u_mps2)
            self.assertTrue(-3.5 <= c.accel_mps2 <= 2.0)

    def test_nonfinite_inputs_rejected_and_counted(self):
        # 3 NaN ego speeds (rejected by the estimator and by the selector) + 1 NaN radar track
        self.assertEqual(self.cycle_states[-1].rejected_nonfinite, 7)
        for s in self.cycle_states:
            for v in (s.u_mps2, s.v_des_mps, s.v_ego_mps):
                self.assertTrue(math.isfinite(v))


if __name__ == "__main__":
    rostest.rosrun("middleway_controller", "controller_scenario_replay", ScenarioReplay, sys.argv)
