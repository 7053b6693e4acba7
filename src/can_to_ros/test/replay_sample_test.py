#!/usr/bin/env python3
"""rostest: the receiver nodelet replaying data/sample_drive.candump publishes what the drive
script (scripts/make_sample_drive.py) put in: speed in m/s, engagement and controls_allowed,
the brake tap, the lead, 16-track radar cycles with the five cars, stamps from the log, and
diagnostics counting the deliberately bad frames."""
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64
from can_to_ros.msg import CanFrame, CruiseState, LeadVehicle, RadarTracks, VehicleState

T0 = 1700000000.0


class ReplaySample(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.msgs = {k: [] for k in ("state", "cruise", "lead", "tracks", "rx", "diag", "vel_x", "clock")}
        subs = [("/car/state", VehicleState, "state"), ("/car/cruise", CruiseState, "cruise"),
                ("/car/lead", LeadVehicle, "lead"), ("/car/radar/tracks", RadarTracks, "tracks"),
                ("/car/can/rx", CanFrame, "rx"), ("/diagnostics", DiagnosticArray, "diag"),
                ("/car/state/vel_x", Float64, "vel_x"), ("/clock", Clock, "clock")]
        self.subs = [rospy.Subscriber(t, ty, self.store(k), queue_size=10000) for t, ty, k in subs]

    def store(self, key):
        def cb(m):
            with self.lock:
                self.msgs[key].append(m)
        return cb

    def diag_value(self, key):
        with self.lock:
            for arr in reversed(self.msgs["diag"]):
                for st in arr.status:
                    for kv in st.values:
                        if kv.key == key:
                            return int(kv.value)
        return None

    def test_replay(self):
        # the whole 60 s drive at 10x, plus margin; done when the log has ended
        deadline = rospy.Time.now() + rospy.Duration(40.0)
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            rospy.sleep(0.5)
            with self.lock:
                done = any(st.message == "log ended" or "bad" in st.message
                           for arr in self.msgs["diag"][-1:] for st in arr.status) and \
                       self.msgs["state"] and self.msgs["state"][-1].header.stamp.to_sec() > T0 + 59.5
            if done:
                rospy.sleep(1.5)  # a last diagnostics update
                break
        with self.lock:
            state, cruise, lead, tracks = (list(self.msgs[k]) for k in ("state", "cruise", "lead", "tracks"))
            rx, vel_x = list(self.msgs["rx"]), list(self.msgs["vel_x"])
        self.assertGreater(len(state), 2900, "SPEED is 50 Hz for 60 s")
        self.assertLess(state[0].header.stamp.to_sec(), T0 + 0.1, "subscribed before the replay started")
        # stamps come from the log, not the wall clock
        self.assertTrue(all(T0 <= m.header.stamp.to_sec() <= T0 + 61 for m in state))
        self.assertAlmostEqual(max(m.speed_mps for m in state), 26.5, delta=0.05)
        at = lambda msgs, t: min(msgs, key=lambda m: abs(m.header.stamp.to_sec() - (T0 + t)))
        self.assertAlmostEqual(at(state, 5.0).speed_mps, 12.5, delta=0.05)  # 2.5 m/s^2 from rest
        self.assertEqual(at(state, 33.0).drive_mode, VehicleState.DRIVE_MODE_SPORT)
        self.assertEqual(at(state, 55.0).drive_mode, VehicleState.DRIVE_MODE_ECO)
        self.assertEqual(at(state, 25.0).drive_mode, VehicleState.DRIVE_MODE_NORMAL)
        self.assertTrue(at(state, 45.2).brake_pressed)
        # cruise: off, main on, engaged with controls allowed, brake tap drops it, re-engaged
        self.assertFalse(at(cruise, 3.0).main_on)
        self.assertTrue(at(cruise, 8.0).main_on)
        self.assertFalse(at(cruise, 8.0).engaged)
        c20 = at(cruise, 20.0)
        self.assertTrue(c20.engaged and c20.controls_allowed)
        self.assertEqual(c20.cruise_state, 8)
        self.assertAlmostEqual(c20.set_speed_mps, 100 / 3.6, places=6)
        self.assertFalse(at(cruise, 45.3).controls_allowed)
        self.assertTrue(at(cruise, 50.0).controls_allowed)
        # lead: none before 20 s (252 m), then 60 m closing
        self.assertFalse(at(lead, 10.0).valid)
        l30 = at(lead, 30.0)
        self.assertTrue(l30.valid)
        self.assertAlmostEqual(l30.distance_m, 50.0, delta=1.0)
        self.assertAlmostEqual(l30.rel_speed_mps, -1.0, delta=0.0125)
        # radar: 20 Hz cycles of 16 tracks, five of them valid
        self.assertGreater(len(tracks), 1000)
        for m in tracks[10:20]:
            self.assertEqual(len(m.tracks), 16)
            self.assertEqual([t.index for t in m.tracks], list(range(16)))
            self.assertEqual(sum(t.valid for t in m.tracks), 5)
            self.assertTrue(all(5.0 <= t.long_dist_m <= 185.0 for t in m.tracks if t.valid))
            self.assertTrue(all(abs(abs(t.lat_dist_m) - 3.6) < 0.2 or abs(t.lat_dist_m) < 0.2
                                for t in m.tracks if t.valid))
            self.assertFalse(any(math.isnan(t.score) for t in m.tracks))
        # raw frames: every frame of the log, bad ones included, stamped from the log
        self.assertGreater(len(rx), 50000)
        self.assertTrue(any(f.id == 0x7E8 for f in rx))
        # /clock from the log stamps, every 5 ms of log time, never backwards
        with self.lock:
            clock = [c.clock.to_sec() for c in self.msgs["clock"]]
        gaps = [b - a for a, b in zip(clock, clock[1:])]
        self.assertGreaterEqual(min(gaps), 0.005 - 1e-6)  # never more often than clock_period
        self.assertLess(max(gaps), 0.05)                  # and dense: the log has frames every few ms
        self.assertGreater(len(clock), 3000)
        self.assertTrue(T0 <= clock[0] < T0 + 0.1 and clock[-1] > T0 + 59.9)
        # the deployment's name for the speed
        self.assertGreater(len(vel_x), 2500)
        # diagnostics count the bad frames of the sample
        self.assertEqual(self.diag_value("bad_checksum"), 2)
        self.assertEqual(self.diag_value("bad_length"), 1)
        self.assertEqual(self.diag_value("unknown_id"), 60)
        self.assertEqual(self.diag_value("bad_log_lines"), 0)


if __name__ == "__main__":
    rospy.init_node("replay_sample_test")
    rostest.rosrun("can_to_ros", "can_to_ros_replay_sample", ReplaySample)
