#!/usr/bin/env python3
"""rostest: the sender's inputs on /diagnostics (TopicDiagnostic) with the documented defaults:
car/cruise/accel_cmd (accel_cmd_min_rate_hz 40, _max_rate_hz 60, _max_stamp_age_s 0.2):
50 Hz fresh OK, 100 Hz WARN too high, 20 Hz WARN too low, 50 Hz stamped 1 s old ERROR;
car/cruise (25..40 Hz, 0.5 s) at 33 Hz fresh OK, then silent: ERROR no events."""
import unittest

import rospy
import rostest
from can_to_ros.msg import AccelCommand, CruiseState
from diagnostic_msgs.msg import DiagnosticStatus

from middleway_common.topic_status import StatusWatch, TopicDriver, describe


def command(stamp):
    m = AccelCommand()
    m.header.stamp = stamp
    m.accel_mps2 = 0.0
    return m


def cruise(stamp):
    m = CruiseState()
    m.header.stamp = stamp
    return m


class TopicDiag(unittest.TestCase):
    def run_phases(self, topic, msg_type, make, phases):
        watch = StatusWatch(topic)
        drv = TopicDriver(topic, msg_type, make)
        try:
            for rate_hz, age_s, level, part in phases:
                drv.set(rate_hz, age_s)
                st, last = watch.wait_level(level, 20.0, part)
                self.assertIsNotNone(st, f"{topic} {rate_hz} Hz, stamps {age_s} s old: wanted level {level} "
                                         f"with '{part}', last {describe(last)}")
                self.assertIn(topic, st.name)
        finally:
            drv.close()

    def test_accel_cmd(self):
        self.run_phases("/car/cruise/accel_cmd", AccelCommand, command,
                        [(50.0, 0.0, DiagnosticStatus.OK, None),
                         (100.0, 0.0, DiagnosticStatus.WARN, "Frequency too high"),
                         (50.0, 0.0, DiagnosticStatus.OK, None),
                         (20.0, 0.0, DiagnosticStatus.WARN, "Frequency too low"),
                         (50.0, 1.0, DiagnosticStatus.ERROR, "Timestamps too far in past")])

    def test_cruise(self):
        self.run_phases("/car/cruise", CruiseState, cruise,
                        [(33.0, 0.0, DiagnosticStatus.OK, None),
                         (0.0, 0.0, DiagnosticStatus.ERROR, "No events recorded")])


if __name__ == "__main__":
    rospy.init_node("accel_command_topic_diag", anonymous=True)
    rostest.rosrun("can_to_ros", "accel_command_topic_diag", TopicDiag)
