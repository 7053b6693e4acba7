#!/usr/bin/python3
"""Drives the pipeline live (wall time) and checks what the bag replay does not:
dynamic_reconfigure reaching each stage, the stale-lead rule, stale cruise (no command),
and the diagnostics of the three nodelets."""
import sys
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from can_to_ros.msg import AccelCommand, CruiseState, LeadVehicle, VehicleState
from diagnostic_msgs.msg import DiagnosticArray
from gps2vsl.msg import VslState
from middleway_controller.msg import MiddlewayState

V_EGO = 20.0
V_SET = 21.0


class LivePipeline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_live_pipeline")
        cls.lock = threading.Lock()
        cls.states, cls.commands, cls.diag = [], [], {}
        cls.publish_lead = True
        cls.publish_cruise = True
        cls.lead_valid = False
        rospy.Subscriber("/middleway/state", MiddlewayState, cls.on_state, queue_size=100)
        rospy.Subscriber("/car/cruise/accel_cmd", AccelCommand, cls.on_cmd, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diag, queue_size=100)
        cls.pub_state = rospy.Publisher("/car/state", VehicleState, queue_size=10)
        cls.pub_cruise = rospy.Publisher("/car/cruise", CruiseState, queue_size=10)
        cls.pub_lead = rospy.Publisher("/car/lead", LeadVehicle, queue_size=10)
        cls.pub_vsl = rospy.Publisher("/vsl/state", VslState, queue_size=10)
        cls.running = True
        cls.thread = threading.Thread(target=cls.feed, daemon=True)
        cls.thread.start()
        time.sleep(3.0)

    @classmethod
    def tearDownClass(cls):
        cls.running = False

    @classmethod
    def on_state(cls, s):
        with cls.lock:
            cls.states.append((time.time(), s))

    @classmethod
    def on_cmd(cls, c):
        with cls.lock:
            cls.commands.append((time.time(), c))

    @classmethod
    def on_diag(cls, d):
        with cls.lock:
            for st in d.status:
                cls.diag[st.name] = {kv.key: kv.value for kv in st.values}

    @classmethod
    def feed(cls):
        k = 0
        while cls.running and not rospy.is_shutdown():
            now = rospy.Time.now()
            s = VehicleState()
            s.header.stamp = now
            s.speed_mps = float("nan") if k in (50, 51) else V_EGO
            cls.pub_state.publish(s)
            if cls.publish_cruise and k % 3 == 0:
                c = CruiseState()
                c.header.stamp = now
                c.main_on = c.engaged = c.controls_allowed = True
                c.cruise_state = 8
                c.set_speed_mps = V_SET
                cls.pub_cruise.publish(c)
            if cls.publish_lead and k % 2 == 0:
                l = LeadVehicle()
                l.header.stamp = now
                l.valid = cls.lead_valid
                l.distance_m = 252.0
                cls.pub_lead.publish(l)
            if k % 50 == 0:
                v = VslState()
                v.header.stamp = now
                v.valid = False
                v.posted_limit_mps = float("nan")
                v.invalid_reason = "outside corridor"
                cls.pub_vsl.publish(v)
            k += 1
            time.sleep(0.02)

    def latest(self, seconds=0.3):
        t_end = time.time()
        with self.lock:
            return [s for t, s in self.states if t > t_end - seconds]

    def wait_for(self, predicate, timeout=5.0):
        t0 = time.time()
        while time.time() - t0 < timeout:
            states = self.latest()
            if states and all(predicate(s) for s in states):
                return states
            time.sleep(0.1)
        self.fail("condition not reached; last state: %s" % (self.latest()[-1:],))

    def test_1_normal_then_reconfigure_each_stage(self):
        # Normal: v_des = set speed 21, ramp settled, u = 0.8 (21 - 20)
        self.wait_for(lambda s: s.mode_name == "Normal" and abs(s.u_mps2 - 0.8) < 1e-6)
        dynamic_reconfigure.client.Client("/speed_controller", timeout=10).update_configuration({"kp": 0.4})
        self.wait_for(lambda s: abs(s.u_nom_mps2 - 0.4) < 1e-6 and abs(s.u_mps2 - 0.4) < 1e-6)
        dynamic_reconfigure.client.Client("/speed_selector", timeout=10).update_configuration({"v_cap_mps": 20.5})
        self.wait_for(lambda s: abs(s.v_des_mps - 20.5) < 1e-9)
        self.wait_for(lambda s: abs(s.u_mps2 - 0.4 * 0.5) < 1e-6)  # after the ramp came down
        dynamic_reconfigure.client.Client("/prevailing_speed_estimator", timeout=10).update_configuration(
            {"window_s": 2.0})
        self.assertEqual(rospy.get_param("/prevailing_speed_estimator/window_s"), 2.0)
        dynamic_reconfigure.client.Client("/speed_controller", timeout=10).update_configuration({"kp": 0.8})
        dynamic_reconfigure.client.Client("/speed_selector", timeout=10).update_configuration({"v_cap_mps": 32.0})
        self.wait_for(lambda s: abs(s.u_mps2 - 0.8) < 1e-6)

    def test_2_stale_lead_forbids_acceleration(self):
        self.wait_for(lambda s: s.u_mps2 > 0.5 and not s.stale_lead)
        type(self).publish_lead = False
        states = self.wait_for(lambda s: s.stale_lead and s.u_safe_mps2 == 0.0)
        for s in states:
            self.assertEqual(s.u_mps2, 0.0)
            self.assertEqual(s.mode_name, "CBF")
        type(self).publish_lead = True
        self.wait_for(lambda s: not s.stale_lead and abs(s.u_mps2 - 0.8) < 1e-6)

    def test_3_stale_cruise_means_no_command(self):
        type(self).publish_cruise = False
        self.wait_for(lambda s: s.stale_cruise and not s.command_published and s.mode_name == "Disengaged")
        t_stale = time.time()
        time.sleep(0.5)
        with self.lock:
            late = [c for t, c in self.commands if t > t_stale]
        self.assertEqual(late, [])
        type(self).publish_cruise = True
        self.wait_for(lambda s: s.command_published and s.mode_name == "Normal")

    def test_4_diagnostics_and_rejections(self):
        t0 = time.time()
        while time.time() - t0 < 5.0:
            with self.lock:
                names = list(self.diag)
            if len([n for n in names if n.endswith(("prevailing speed", "speed selector", "speed controller"))]) == 3:
                break
            time.sleep(0.2)
        with self.lock:
            diag = dict(self.diag)
        est = [v for n, v in diag.items() if n.endswith("prevailing speed")]
        sel = [v for n, v in diag.items() if n.endswith("speed selector")]
        ctl = [v for n, v in diag.items() if n.endswith("speed controller")]
        self.assertTrue(est and sel and ctl, list(diag))
        self.assertEqual(sel[0]["rejected_nonfinite"], "2")  # the two NaN ego speeds
        self.assertGreater(int(ctl[0]["commands_published"]), 100)
        self.assertEqual(self.latest()[-1].rejected_nonfinite, 2)


if __name__ == "__main__":
    rostest.rosrun("middleway_controller", "controller_live_pipeline", LivePipeline, sys.argv)
