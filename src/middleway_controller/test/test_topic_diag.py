#!/usr/bin/env python3
"""rostest: every input of the three nodelets is watched on /diagnostics by a TopicDiagnostic
with the documented defaults (core/input_rates.h, config/middleway.yaml). All inputs at the
car's rates with fresh stamps: each OK; each at a rate below its min: WARN "Frequency too low";
each at its rate with stamps 3 s old (every max_stamp_age_s is at most 1 s): ERROR. The nodes'
own outputs are remapped away (topic_diag.test), so the test is the only publisher."""
import unittest

import rospy
import rostest
from can_to_ros.msg import CruiseState, LeadVehicle, RadarTracks, VehicleState
from diagnostic_msgs.msg import DiagnosticStatus
from gps2vsl.msg import VslState
from middleway_controller.msg import PrevailingSpeed, SpeedSetpoint

from middleway_common.topic_status import StatusWatch, TopicDriver, describe

# (node, topic, type, right rate Hz (the car's), a rate below the default min Hz)
INPUTS = [
    ("prevailing_speed_estimator", "/car/state", VehicleState, 50.0, 15.0),      # min 40
    ("prevailing_speed_estimator", "/car/radar/tracks", RadarTracks, 20.0, 5.0),  # min 15
    ("speed_selector", "/car/state", VehicleState, None, None),                  # driven above
    ("speed_selector", "/car/cruise", CruiseState, 33.0, 10.0),                  # min 25
    ("speed_selector", "/vsl/state", VslState, 10.0, 3.0),                        # min 8
    ("speed_selector", "/middleway/prevailing_speed", PrevailingSpeed, 20.0, 5.0),  # min 15
    ("speed_controller", "/middleway/speed_setpoint", SpeedSetpoint, 50.0, 15.0),  # min 40
    ("speed_controller", "/car/lead", LeadVehicle, 5.0, 1.5),                    # min 4
]
OLD_S = 3.0


def maker(msg_type):
    def make(stamp):
        m = msg_type()
        m.header.stamp = stamp
        return m
    return make


class TopicDiag(unittest.TestCase):
    def test_every_input(self):
        rospy.init_node("controller_topic_diag", anonymous=True)
        watches = [(node, topic, StatusWatch(topic, node)) for node, topic, *_ in INPUTS]
        drivers = [(TopicDriver(topic, t, maker(t)), ok_hz, low_hz) for _, topic, t, ok_hz, low_hz in INPUTS if ok_hz]
        try:
            for name, level, part, pick in [
                    ("right rate", DiagnosticStatus.OK, None, lambda ok, low: (ok, 0.0)),
                    ("rate too low", DiagnosticStatus.WARN, "Frequency too low", lambda ok, low: (low, 0.0)),
                    ("old stamps", DiagnosticStatus.ERROR, "Timestamps too far in past",
                     lambda ok, low: (ok, OLD_S))]:
                for drv, ok_hz, low_hz in drivers:
                    drv.set(*pick(ok_hz, low_hz))
                for node, topic, watch in watches:
                    st, last = watch.wait_level(level, 20.0, part)
                    self.assertIsNotNone(st, f"{name}: {node} {topic}: wanted level {level} with '{part}', "
                                             f"last {describe(last)}")
                    self.assertIn(topic, st.name)
                    rospy.loginfo("%s: %s", name, describe(st))
        finally:
            for drv, _, _ in drivers:
                drv.close()


if __name__ == "__main__":
    rostest.rosrun("middleway_controller", "controller_topic_diag", TopicDiag)
