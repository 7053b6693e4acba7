#!/usr/bin/env python3
"""rostest: frames published on /sim/can/frames come out as /car/state and /car/cruise, stamped
with the frames' stamps; a frame with a bad checksum changes nothing."""
import threading
import unittest

import rospy
import rostest
from can_to_ros.msg import CanFrame, CruiseState, VehicleState


def checksum(fid, data):
    return (len(data) + (fid & 0xFF) + ((fid >> 8) & 0xFF) + sum(data[:-1])) & 0xFF


def frame(fid, payload, stamp, bus=0, corrupt=False):
    data = bytearray(payload)
    data[-1] = checksum(fid, data) ^ (0xFF if corrupt else 0)
    m = CanFrame()
    m.header.stamp = rospy.Time.from_sec(stamp)
    m.bus, m.id, m.dlc, m.data = bus, fid, len(data), bytes(data)
    return m


def speed_frame(kph, stamp, corrupt=False):
    raw = int(round(kph / 0.01))
    return frame(0xB4, [0, 0, 0, 0, 0, raw >> 8, raw & 0xFF, 0], stamp, corrupt=corrupt)


class TopicSource(unittest.TestCase):
    def test_frames_in_typed_topics_out(self):
        lock = threading.Lock()
        states, cruises = [], []
        rospy.Subscriber("/car/state", VehicleState, lambda m: (lock.acquire(), states.append(m), lock.release()))
        rospy.Subscriber("/car/cruise", CruiseState, lambda m: (lock.acquire(), cruises.append(m), lock.release()))
        pub = rospy.Publisher("/sim/can/frames", CanFrame, queue_size=100)
        deadline = rospy.Time.now() + rospy.Duration(20)
        while pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.1)
        rospy.sleep(1.0)
        pub.publish(speed_frame(72.0, 500.0))
        rospy.sleep(0.3)
        pub.publish(speed_frame(150.0, 500.02, corrupt=True))
        rospy.sleep(0.3)
        # PCM_CRUISE: GAS_RELEASED (bit 4) + CRUISE_ACTIVE (bit 5), CRUISE_STATE 8 in byte 6 bits 7..4
        pub.publish(frame(0x1D2, [0x30, 0, 0, 0, 0, 0, 0x80, 0], 500.03))
        rospy.sleep(0.3)
        pub.publish(speed_frame(90.0, 500.04))
        deadline = rospy.Time.now() + rospy.Duration(10)
        while rospy.Time.now() < deadline:
            with lock:
                if len(states) >= 2 and cruises:
                    break
            rospy.sleep(0.1)
        with lock:
            self.assertEqual(len(states), 2, "the corrupted frame must not publish")
            self.assertAlmostEqual(states[0].speed_mps, 20.0, places=6)
            self.assertAlmostEqual(states[0].header.stamp.to_sec(), 500.0, places=6)
            self.assertAlmostEqual(states[1].speed_mps, 25.0, places=6)
            self.assertAlmostEqual(states[1].header.stamp.to_sec(), 500.04, places=6)
            self.assertEqual(len(cruises), 1)
            self.assertTrue(cruises[0].engaged)
            self.assertEqual(cruises[0].cruise_state, 8)
            self.assertTrue(cruises[0].controls_allowed)


if __name__ == "__main__":
    rospy.init_node("topic_source_test")
    rostest.rosrun("can_to_ros", "can_to_ros_topic_source", TopicSource)
