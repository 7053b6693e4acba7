#!/usr/bin/env python3
"""rostest: feed faults make /vsl/state invalid in time with the right reason; it recovers."""
import json
import subprocess
import sys
import threading
import time
import unittest
import urllib.request

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from gps2vsl.msg import VslState

GANTRY = 55  # westbound, MM 61.25: held while the car stands at MM 61.15


class Faults(unittest.TestCase):
    def setUp(self):
        rospy.init_node("rostest_faults", anonymous=True)
        self.port = rospy.get_param("~port")
        self.staleness_s = rospy.get_param("~staleness_s")
        self.period_s = rospy.get_param("~fetch_period_s")
        self.timeout_s = rospy.get_param("~total_timeout_s")
        self.lock = threading.Lock()
        self.last = None
        self.arrivals = []  # wall time of each /vsl/state
        self.server = None
        self.feed_diag = {}  # the latest "VSL feed" diagnostics, key -> value
        rospy.Subscriber("/vsl/state", VslState, self.on_state, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=10)

    def tearDown(self):
        self.stop_server()

    def on_state(self, m):
        with self.lock:
            self.last = m
            self.arrivals.append(time.monotonic())

    def on_diag(self, m):
        for st in m.status:
            if st.name.endswith("VSL feed"):
                with self.lock:
                    self.feed_diag = {kv.key: kv.value for kv in st.values}

    def check_conflict(self):
        # Two different valid limits for every gantry: the limit is invalid at the next fetch,
        # not after the staleness limit (issue 11), says why, and shows on diagnostics.
        self.fault("conflict")
        prefix = f"feed error: gantry {GANTRY} conflicting rows: "
        limit = self.period_s + self.timeout_s + 1.0
        took, m = self.wait_for(lambda m: not m.valid, limit, "conflict")
        rospy.loginfo("conflict: invalid after %.2f s: %s", took, m.invalid_reason)
        self.assertLessEqual(took, limit, "conflict")
        self.assertTrue(m.invalid_reason.startswith(prefix), m.invalid_reason)
        a, b = (int(v) for v in m.invalid_reason[len(prefix):].split(", "))
        self.assertNotEqual(a, b)
        self.assertTrue(all(30 <= v <= 70 and v % 5 == 0 for v in (a, b)), m.invalid_reason)
        self.assertEqual(m.gantry_id, GANTRY)
        self.wait_for(lambda m: f"{GANTRY}: {a}, {b}" in self.feed_diag.get("gantries with conflicting rows", ""),
                      2.0, "conflict on diagnostics")
        self.assertGreater(int(self.feed_diag["rows conflicting"]), 0)
        self.fault("none")
        took, m = self.wait_for(self.valid, limit, "conflict recovery")
        rospy.loginfo("conflict: valid again after %.2f s", took)
        self.assertLessEqual(took, limit, "conflict recovery")

    def start_server(self):
        self.server = subprocess.Popen(
            [sys.executable, rospy.get_param("~server"), "--schedule", rospy.get_param("~schedule"),
             "--layout", "project", "--port", str(self.port), "--clock", "ros"],
            stdout=subprocess.PIPE, text=True)
        line = self.server.stdout.readline()
        self.assertIn(f"127.0.0.1:{self.port}", line)

    def stop_server(self):
        if self.server is not None:
            self.server.kill()
            self.server.wait()
            self.server = None

    def fault(self, query):
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/control?fault={query}", timeout=5) as r:
            self.assertEqual(json.load(r)["fault"], query.split("&")[0])

    def wait_for(self, pred, limit_s, what):
        t0 = time.monotonic()
        while time.monotonic() - t0 < limit_s + 30.0:
            with self.lock:
                m = self.last
            if m is not None and pred(m):
                return time.monotonic() - t0, m
            time.sleep(0.02)
        self.fail(f"{what}: not within {limit_s + 30.0:.0f} s")

    def valid(self, m):
        return m.valid and m.gantry_id == GANTRY

    def check_fault(self, name, inject, clear, reason):
        inject()
        took, m = self.wait_for(lambda m: not m.valid, self.staleness_s, name)
        rospy.loginfo("%s: invalid after %.2f s: %s", name, took, m.invalid_reason)
        # The last good value was fetched at most one period before the fault: invalid no
        # later than the staleness limit after it (plus a publish period and scheduling slack).
        self.assertLessEqual(took, self.staleness_s + 0.5, name)
        self.assertGreater(took, self.staleness_s - self.period_s - 0.5, f"{name}: invalid too early")
        self.assertEqual(m.invalid_reason, reason, name)
        self.assertEqual(m.gantry_id, GANTRY)
        self.assertGreater(m.age_s, self.staleness_s)
        clear()
        took, m = self.wait_for(self.valid, self.period_s + self.timeout_s + 1.0, name + " recovery")
        rospy.loginfo("%s: valid again after %.2f s", name, took)
        self.assertLessEqual(took, self.period_s + self.timeout_s + 1.0, name + " recovery")
        self.assertEqual(m.invalid_reason, "")
        self.assertLess(m.age_s, self.period_s + 1.0)
        return took

    def test_faults_in_turn(self):
        self.start_server()
        _, m = self.wait_for(self.valid, 40.0, "first valid state")
        self.assertIn(int(m.posted_limit_mph), range(30, 71, 5))
        with self.lock:
            self.arrivals.clear()
        t_start = time.monotonic()

        self.check_fault("server down", self.stop_server, self.start_server,
                         "feed stale: connection refused")
        self.check_fault("slow server (5 s)", lambda: self.fault("delay&seconds=5"), lambda: self.fault("none"),
                         "feed stale: timeout")
        self.check_fault("garbage", lambda: self.fault("garbage"), lambda: self.fault("none"),
                         "feed stale: malformed JSON")
        self.check_fault("out of range", lambda: self.fault("out_of_range"), lambda: self.fault("none"),
                         f"feed stale: gantry {GANTRY} limit 99 mph out of range [30, 70] step 5")
        self.check_fault("hung connection", lambda: self.fault("hang"), lambda: self.fault("none"),
                         "feed stale: timeout")
        self.check_conflict()

        # On time throughout: 10 Hz, no gap while fetches failed or hung.
        with self.lock:
            arr = list(self.arrivals)
        span = arr[-1] - arr[0]
        gaps = [b - a for a, b in zip(arr, arr[1:])]
        rate = (len(arr) - 1) / span
        rospy.loginfo("published %d states over %.1f s: %.2f Hz, largest gap %.3f s",
                      len(arr), span, rate, max(gaps))
        self.assertGreater(span, 40.0)
        self.assertAlmostEqual(rate, 10.0, delta=0.5)
        # A fetch blocking the publisher would leave a gap of seconds (3 s total timeout, hang).
        self.assertLess(max(gaps), 0.5)
        self.assertLess(time.monotonic() - t_start, 150.0, "the bag's stop is 150 s long")


if __name__ == "__main__":
    rostest.rosrun("gps2vsl", "gps2vsl_faults", Faults, sys.argv)
