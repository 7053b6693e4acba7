#!/usr/bin/python3
"""Starts each nodelet standalone (estimator_node, selector_node, controller_node) with NaN,
+Inf, -Inf, a negative and an out-of-range value of each numeric parameter and asserts that it
refuses: exit status 1 within the time limit and a message naming the parameter. The parameter
list and ranges come from middleway_controller_print_defaults (the core tables); a node started
with the defaults keeps running (the check can tell the two apart)."""
import json
import os
import subprocess
import sys
import time
import unittest
from concurrent.futures import ThreadPoolExecutor

import rospy
import rostest

NODES = {"prevailing_speed_estimator": "estimator_node", "speed_selector": "selector_node",
         "speed_controller": "controller_node"}
START_TIMEOUT_S = 60.0


def find_exe(name):
    # devel space (catkin_find), then the package's lib folder in an install space
    out = subprocess.run(["catkin_find", "--first-only", "middleway_controller", name],
                         capture_output=True, text=True)
    path = out.stdout.strip()
    if not path:
        raise RuntimeError("cannot find %s (catkin_find)" % name)
    return path


def bad_values(entry):
    lo, hi = entry["min"], entry["max"]
    negative = min(-1.0, lo - 1.0)
    if entry["kind"] == "count":
        # NaN and the infinities reach an int parameter as doubles: a wrong type
        return [float("nan"), float("inf"), float("-inf"), int(negative), int(hi) + 1]
    return [float("nan"), float("inf"), float("-inf"), negative, hi + 1.0]


class ParamRefusal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_param_refusal", anonymous=True)
        out = subprocess.run([find_exe("middleway_controller_print_defaults")], check=True,
                             capture_output=True, text=True).stdout
        cls.tables = json.loads(out)
        cls.counter = 0

    def start(self, node, params):
        type(self).counter += 1
        name = "refusal_%s_%d" % (node, self.counter)
        for k, v in params.items():
            rospy.set_param("/%s/%s" % (name, k), v)
        proc = subprocess.Popen([find_exe(NODES[node]), "__name:=" + name], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        return name, proc

    def run_case(self, node, param, value):
        name, proc = self.start(node, {param: value})
        try:
            out, _ = proc.communicate(timeout=START_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
            return (node, param, value, "still running after %.0f s" % START_TIMEOUT_S, out)
        finally:
            rospy.delete_param("/" + name)  # the case's private namespace
        if proc.returncode != 1:
            return (node, param, value, "exit status %d" % proc.returncode, out)
        if "refusing to start" not in out or param not in out:
            return (node, param, value, "no message naming the parameter", out)
        return None

    def test_1_defaults_start(self):
        for node in NODES:
            name, proc = self.start(node, {})
            time.sleep(4.0)
            running = proc.poll() is None
            proc.terminate()
            out, _ = proc.communicate(timeout=20)
            if rospy.has_param("/" + name):
                rospy.delete_param("/" + name)
            self.assertTrue(running, "%s exited with the defaults: %s" % (node, out))

    def test_2_every_bad_value_refused(self):
        cases = []
        for node, table in self.tables.items():
            for param, entry in table.items():
                if entry["kind"] == "flag":
                    continue
                for value in bad_values(entry):
                    cases.append((node, param, value))
        self.assertGreater(len(cases), 200)
        with ThreadPoolExecutor(max_workers=4) as pool:
            failures = [f for f in pool.map(lambda c: self.run_case(*c), cases) if f]
        msg = "\n".join("%s %s=%r: %s\n%s" % (n, p, v, why, out[-400:]) for n, p, v, why, out in failures[:5])
        self.assertEqual(len(failures), 0, "%d of %d cases not refused:\n%s" % (len(failures), len(cases), msg))


if __name__ == "__main__":
    rostest.rosrun("middleway_controller", "controller_param_refusal", ParamRefusal, sys.argv)
