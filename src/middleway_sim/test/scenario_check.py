#!/usr/bin/env python3
"""rostest checker of one closed-loop scenario through middleway_sim.

Waits for the simulator's summary JSON (written when the drive ends), with /middleway/state
and /sim/truth recorded meanwhile, then asserts (private params; empty = not checked):
  ~summary          the summary path the simulator writes
  ~expect_modes     engaged modes that must occur in this order, e.g. "VSL,CBF,VSL"
                    (a subsequence of the sequence of distinct consecutive modes)
  ~expect_transitions  modes entered in this order within time windows (sim time, s), e.g.
                    "VSL@4-8,Middleway@45-65,VSL@70-80,CBF@85-95": each a later stretch of
                    engaged /middleway/state in that mode, starting inside its window (a
                    first window spans the time before the first event: on a loaded machine
                    this checker may connect some seconds into the drive)
  ~accel_min/max    realised ego acceleration bounds (truth), m/s^2 (default -3.8 / 2.05:
                    the car's ACC limits -3.5 / 2.0 plus drag and lag overshoot)
  ~u_min/max        the controller's command bounds (default -3.5 / 2.0)
  ~max_speed_after  "A[-B]:V": ego speed <= V m/s from sim time A on (until B)
  ~min_speed_below  the ego's lowest speed must be below this (stop-and-go happened)
  ~reach_speed_in   "A-B:V": the ego's highest speed in [A, B] s at least V m/s (e.g. the limit
                    before a drop was in force: a drop in force from the start fails it)
  ~flag_window      "FIELD@A-B": a /middleway/state boolean FIELD true somewhere in [A, B+2] s
                    and false again from B+10 s on (also ~flag_window_2)
  ~min_engaged_s    the summary's engaged time at least this
Always: no collision (summary and truth), the summary has exactly the documented keys.
"""
import json
import os
import sys
import time
import unittest

import rospy
import rostest
from middleway_controller.msg import MiddlewayState
from middleway_sim.msg import SimTruth

KEYS = {"mode_share", "mode_share_paper_rule", "paper_rule_s", "paper_rule_tolerance_mps", "collisions", "min_gap_m", "min_time_headway_s", "accel_min_mps2", "accel_max_mps2",
        "jerk_p99_mps3", "prevailing_deficit_mean_mps", "prevailing_deficit_p95_mps",
        "time_10mph_below_prevailing_s", "vsl_compliance_share", "engaged_s", "duration_s"}


class Scenario(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("scenario_check", anonymous=True)
        cls.states, cls.truth = [], []
        cls.t0 = None
        rospy.Subscriber("/middleway/state", MiddlewayState, lambda m: cls.states.append(m), queue_size=1000)
        cls.last_truth_wall = time.time()

        def on_truth(m):
            cls.truth.append(m)
            cls.last_truth_wall = time.time()
        rospy.Subscriber("/sim/truth", SimTruth, on_truth, queue_size=1000)
        path = rospy.get_param("~summary")
        timeout = rospy.get_param("~timeout_s", 240.0)
        start = time.time()
        while not os.path.exists(path) and time.time() - start < timeout and not rospy.is_shutdown():
            # Fail fast when the simulator never started or died (no truth for a long while).
            if time.time() - start > 80.0 and (not cls.truth or time.time() - cls.last_truth_wall > 20.0):
                break
            time.sleep(0.2)
        time.sleep(0.5)  # the file is written in one go; let the last messages arrive
        cls.summary = None
        if os.path.exists(path):
            with open(path) as f:
                cls.summary = json.load(f)
        # The drive's start on ROS time (any truth message tells it, even if the first were missed).
        cls.t0 = cls.truth[0].header.stamp.to_sec() - cls.truth[0].sim_time_s if cls.truth else 0.0

    def rel(self, msg):
        return msg.header.stamp.to_sec() - self.t0

    def test_summary_written_with_its_keys(self):
        self.assertIsNotNone(self.summary, "the simulator wrote no summary (the drive did not finish)")
        self.assertEqual(set(self.summary), KEYS)
        self.assertGreater(self.summary["duration_s"], 0)
        self.assertGreaterEqual(self.summary["engaged_s"], rospy.get_param("~min_engaged_s", 1.0))

    def test_no_collision(self):
        self.assertTrue(self.truth, "no /sim/truth received")
        self.assertFalse(any(m.collision for m in self.truth), "collision in /sim/truth")
        self.assertIsNotNone(self.summary)
        self.assertEqual(self.summary["collisions"], 0)
        self.assertGreater(min(m.gap_m for m in self.truth if m.lead_present) if any(m.lead_present for m in self.truth) else 1.0, 0.0)

    def test_acceleration_within_limits(self):
        lo, hi = rospy.get_param("~accel_min", -3.8), rospy.get_param("~accel_max", 2.05)
        engaged = [m for m in self.truth if m.cruise_engaged]
        self.assertTrue(engaged, "never engaged")
        a = [m.ego_accel_mps2 for m in engaged]
        self.assertGreaterEqual(min(a), lo)
        self.assertLessEqual(max(a), hi)
        ulo, uhi = rospy.get_param("~u_min", -3.5), rospy.get_param("~u_max", 2.0)
        u = [m.u_mps2 for m in self.states if m.engaged and m.command_published]
        self.assertTrue(u, "no command published while engaged")
        self.assertGreaterEqual(min(u), ulo - 1e-6)
        self.assertLessEqual(max(u), uhi + 1e-6)

    def test_expected_mode_transitions(self):
        expect = [m for m in rospy.get_param("~expect_modes", "").split(",") if m]
        if not expect:
            return
        seq = []
        for m in self.states:
            if m.engaged and (not seq or seq[-1] != m.mode_name):
                seq.append(m.mode_name)
        it = iter(seq)
        self.assertTrue(all(any(x == e for x in it) for e in expect),
                        f"expected modes {expect} in order, got {seq[:60]}")

    def segments(self):
        """Stretches of engaged /middleway/state in one mode: [mode, start_s, end_s]."""
        seg = []
        for m in self.states:
            if not m.engaged:
                continue
            t = self.rel(m)
            if not seg or seg[-1][0] != m.mode_name:
                seg.append([m.mode_name, t, t])
            seg[-1][2] = t
        return seg

    def test_expected_transitions_with_times(self):
        spec = rospy.get_param("~expect_transitions", "")
        seg = self.segments()
        shown = ", ".join(f"{m}@{a:.1f}-{b:.1f}" for m, a, b in seg[:40])
        print(f"scenario: engaged modes {shown}", file=sys.stderr)
        if not spec:
            return
        i = 0
        for item in spec.split(","):
            mode, window = item.strip().split("@")
            a, b = (float(x) for x in window.split("-"))
            while i < len(seg) and not (seg[i][0] == mode and a <= seg[i][1] <= b):
                i += 1
            self.assertLess(i, len(seg), f"expected {mode} entered within [{a}, {b}] s after the earlier "
                                         f"transitions of {spec}; got {shown}")
            i += 1

    def test_speed_conditions(self):
        spec = rospy.get_param("~max_speed_after", "")
        if spec:
            when, v = spec.split(":")
            v = float(v)
            a, _, b = when.partition("-")
            a, b = float(a), float(b) if b else float("inf")
            after = [m.ego_speed_mps for m in self.truth if a <= self.rel(m) <= b]
            self.assertTrue(after, f"no truth in [{a}, {b}] s")
            self.assertLessEqual(max(after), v)
        reach = rospy.get_param("~reach_speed_in", "")
        if reach:
            when, v = reach.split(":")
            a, b = (float(x) for x in when.split("-"))
            inside = [m.ego_speed_mps for m in self.truth if a <= self.rel(m) <= b]
            self.assertTrue(inside, f"no truth in [{a}, {b}] s")
            self.assertGreaterEqual(max(inside), float(v), f"the ego never reached {v} m/s in [{a}, {b}] s")
        below = rospy.get_param("~min_speed_below", 0.0)
        if below:
            self.assertLess(min(m.ego_speed_mps for m in self.truth), below)

    def test_flag_window(self):
        for key in ("~flag_window", "~flag_window_2"):
            spec = rospy.get_param(key, "")
            if spec:
                self.check_flag(spec)

    def check_flag(self, spec):
        field, window = spec.split("@")
        a, b = (float(x) for x in window.split("-"))
        inside = [getattr(m, field) for m in self.states if a <= self.rel(m) <= b + 2.0]
        after = [getattr(m, field) for m in self.states if self.rel(m) >= b + 10.0]
        self.assertTrue(any(inside), f"{field} never true in [{a}, {b + 2}] s")
        self.assertTrue(after, f"no /middleway/state after {b + 10} s")
        late = [round(self.rel(m), 2) for m in self.states if self.rel(m) >= b + 10.0 and getattr(m, field)]
        self.assertFalse(late, f"{field} still true after {b + 10} s, at {late[:20]} (of {len(after)})")


if __name__ == "__main__":
    rostest.rosrun("middleway_sim", "scenario_check", Scenario, sys.argv)
