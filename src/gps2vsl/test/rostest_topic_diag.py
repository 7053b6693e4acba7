#!/usr/bin/env python3
"""rostest: /gps/fix is watched by a TopicDiagnostic with the node's documented defaults
(gps_fix_min_rate_hz 4, gps_fix_max_rate_hz 12, gps_fix_max_stamp_age_s 1): 5 Hz fresh fixes
are OK; 30 Hz is WARN (too high); 1 Hz is WARN (too low); 5 Hz stamped 3 s old is ERROR."""
import unittest

import rospy
import rostest
from sensor_msgs.msg import NavSatFix, NavSatStatus

from middleway_common.topic_status import StatusWatch, TopicDriver, describe
from diagnostic_msgs.msg import DiagnosticStatus

TOPIC = "/gps/fix"


def fix(stamp):
    m = NavSatFix()
    m.header.stamp = stamp
    m.header.frame_id = "gps"
    m.status.status = NavSatStatus.STATUS_FIX
    m.latitude, m.longitude = 36.0, -86.6  # where does not matter here
    return m


class TopicDiag(unittest.TestCase):
    def test_rate_and_stamp_age(self):
        rospy.init_node("rostest_topic_diag", anonymous=True)
        watch = StatusWatch(TOPIC)
        drv = TopicDriver(TOPIC, NavSatFix, fix)
        timeout_s = rospy.get_param("~phase_timeout_s", 20.0)
        try:
            for rate_hz, age_s, level, part in [(5.0, 0.0, DiagnosticStatus.OK, None),
                                                (30.0, 0.0, DiagnosticStatus.WARN, "Frequency too high"),
                                                (5.0, 0.0, DiagnosticStatus.OK, None),
                                                (1.0, 0.0, DiagnosticStatus.WARN, "Frequency too low"),
                                                (5.0, 3.0, DiagnosticStatus.ERROR, "Timestamps too far in past")]:
                drv.set(rate_hz, age_s)
                st, last = watch.wait_level(level, timeout_s, part)
                self.assertIsNotNone(st, f"{rate_hz} Hz, stamps {age_s} s old: wanted level {level} with "
                                         f"'{part}', last {describe(last)}")
                self.assertIn(TOPIC, st.name)
                rospy.loginfo("%.0f Hz, %.0f s old: %s", rate_hz, age_s, describe(st))
        finally:
            drv.close()


if __name__ == "__main__":
    rostest.rosrun("gps2vsl", "rostest_topic_diag", TopicDiag)
