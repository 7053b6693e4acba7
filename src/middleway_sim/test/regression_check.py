#!/usr/bin/env python3
"""rostest: the controller stack in replay reproduces the recorded /middleway/state.

The bag (~bag) holds a simulated closed-loop drive: the controller's inputs (/car/state,
/car/cruise, /car/lead, /car/radar/tracks, /vsl/state) and the /middleway/state the stack
published live. The launch file replays the inputs into middleway_controller's launch file
(the recorded state remapped away) and this node compares the new /middleway/state with the
recorded one, message by message (same header.stamp: every cycle is stamped with the
VehicleState that triggered it). Tolerances (params):
  ~min_matched_share   0.95  recorded cycles that the replay reproduced (same stamp)
  ~min_mode_agreement  0.98  matched cycles in the same mode
  ~u_p95_mps2          0.05  95th percentile of |u - u_recorded|
  ~u_max_mps2          0.50  largest |u - u_recorded|
  ~v_pr_p95_mps        0.10  95th percentile of |v_pr - v_pr_recorded| (both valid)
"""
import sys
import time
import unittest

import rosbag
import rospy
import rostest
from middleway_controller.msg import MiddlewayState


def p95(values):
    v = sorted(values)
    return v[int(0.95 * (len(v) - 1))] if v else 0.0


class Regression(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("regression_check", anonymous=True)
        cls.live = {}
        cls.last_wall = time.time()

        def on_state(m):
            cls.live[round(m.header.stamp.to_sec(), 6)] = m
            cls.last_wall = time.time()
        rospy.Subscriber("/middleway/state", MiddlewayState, on_state, queue_size=5000)
        cls.recorded = {}
        with rosbag.Bag(rospy.get_param("~bag")) as bag:
            for _, m, _ in bag.read_messages(topics=["/middleway/state"]):
                cls.recorded[round(m.header.stamp.to_sec(), 6)] = m
        start = time.time()
        timeout = rospy.get_param("~timeout_s", 150.0)
        last_stamp = max(cls.recorded) if cls.recorded else 0
        while time.time() - start < timeout and not rospy.is_shutdown():
            if cls.live and max(cls.live) >= last_stamp - 0.05:
                break
            if cls.live and time.time() - cls.last_wall > 10.0:
                break  # the player finished
            time.sleep(0.2)
        time.sleep(1.0)
        m = [(r, cls.live[k]) for k, r in cls.recorded.items() if k in cls.live]
        du = [abs(a.u_mps2 - b.u_mps2) for a, b in m if a.command_published and b.command_published]
        dv = [abs(a.v_pr_mps - b.v_pr_mps) for a, b in m if a.v_pr_valid and b.v_pr_valid]
        print(f"regression: {len(m)}/{len(cls.recorded)} cycles matched, modes agree "
              f"{sum(a.mode == b.mode for a, b in m) / max(1, len(m)):.4f}, |du| p95 {p95(du):.4f} max "
              f"{max(du) if du else 0:.4f} m/s^2, |dv_pr| p95 {p95(dv):.4f} m/s", file=sys.stderr)

    def matched(self):
        return [(r, self.live[k]) for k, r in self.recorded.items() if k in self.live]

    def test_recorded_cycles_are_reproduced(self):
        self.assertGreater(len(self.recorded), 1000, "the bag holds too few /middleway/state")
        share = len(self.matched()) / len(self.recorded)
        self.assertGreaterEqual(share, rospy.get_param("~min_matched_share", 0.95),
                                f"{len(self.matched())} of {len(self.recorded)} cycles reproduced")

    def test_modes_agree(self):
        m = self.matched()
        self.assertTrue(m)
        agree = sum(a.mode == b.mode for a, b in m) / len(m)
        self.assertGreaterEqual(agree, rospy.get_param("~min_mode_agreement", 0.98))
        self.assertGreater(len({a.mode for a, _ in m}), 1, "a regression bag should exercise more than one mode")

    def test_commands_agree(self):
        d = [abs(a.u_mps2 - b.u_mps2) for a, b in self.matched() if a.command_published and b.command_published]
        self.assertTrue(d)
        self.assertLessEqual(p95(d), rospy.get_param("~u_p95_mps2", 0.05))
        self.assertLessEqual(max(d), rospy.get_param("~u_max_mps2", 0.5))

    def test_prevailing_speed_agrees(self):
        d = [abs(a.v_pr_mps - b.v_pr_mps) for a, b in self.matched() if a.v_pr_valid and b.v_pr_valid]
        self.assertTrue(d, "v_pr never valid in the bag")
        self.assertLessEqual(p95(d), rospy.get_param("~v_pr_p95_mps", 0.10))


if __name__ == "__main__":
    rostest.rosrun("middleway_sim", "regression_check", Regression, sys.argv)
