#!/usr/bin/env python3
"""launch/vehicle.launch without its interfaces: the receiver and the sender both report
the missing interface on /diagnostics (ERROR, interface named), and keep running.

diagnostic_updater publishes a placeholder ("Node starting up", level OK) for each task as it
is added, before the task's first update; a test that subscribes early enough sees it first,
so placeholders are skipped and the test waits for the tasks' own status."""
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus


UPDATER_PLACEHOLDER = "Node starting up"  # diagnostic_updater's addedTaskCallback


class VehicleLaunch(unittest.TestCase):
    def test_missing_interfaces_reported(self):
        seen = {}
        lock = threading.Lock()

        def cb(msg):
            with lock:
                for st in msg.status:
                    if st.message != UPDATER_PLACEHOLDER:
                        seen[st.name] = st

        rospy.Subscriber("/diagnostics", DiagnosticArray, cb)
        read_only = rospy.get_param("~read_only", False)
        deadline = rospy.Time.now() + rospy.Duration(40)
        want = ["CAN receive", "ACC_CONTROL sender"]
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            with lock:
                if all(any(w in name for name in seen) for w in want):
                    break
            rospy.sleep(0.2)
        with lock:
            rx = [s for n, s in seen.items() if "CAN receive" in n]
            tx = [s for n, s in seen.items() if "ACC_CONTROL sender" in n]
        self.assertTrue(rx, f"no receiver diagnostics; seen {list(seen)}")
        self.assertTrue(tx, f"no sender diagnostics; seen {list(seen)}")
        self.assertEqual(rx[0].level, DiagnosticStatus.ERROR, rx[0].message)
        self.assertIn("mwcan0", rx[0].message)
        self.assertIn("mwcan1", rx[0].message)
        values = {kv.key: kv.value for kv in rx[0].values}
        self.assertIn("mwcan0_status", values)
        self.assertEqual(values["mwcan0_frames"], "0")
        tv = {kv.key: kv.value for kv in tx[0].values}
        self.assertEqual(tv["allow_list"].split(" ")[1], "[0x343@bus0,0x411@bus0]")
        if read_only:
            self.assertEqual(tv["read_only"], "True")
            self.assertEqual(tv["last_reason"], "read_only")
            self.assertEqual(tv["frames_sent"], "0")
        else:
            self.assertEqual(tx[0].level, DiagnosticStatus.ERROR, tx[0].message)
            self.assertIn("mwcan0", tx[0].message)


if __name__ == "__main__":
    rospy.init_node("socketcan_vehicle_launch_test")
    rostest.rosrun("can_to_ros", "socketcan_vehicle_launch_test", VehicleLaunch)
