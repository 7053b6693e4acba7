#!/usr/bin/python3
"""Drives the pipeline live (wall time) and checks what the bag replay does not:
dynamic_reconfigure reaching the laws of each stage (and a bad request refused), hold back on
stale lead information, the forward-collision warning, stale cruise (no command), and the
diagnostics of the three nodelets."""
import sys
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from can_to_ros.msg import AccelCommand, CruiseState, LeadVehicle, RadarTrack, RadarTracks, VehicleState
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from gps2vsl.msg import VslState
from middleway_controller.msg import MiddlewayState

V_EGO = 20.0
V_SET = 21.0
TRACK_REL_MPS = 5.0  # one faster vehicle: v_pr = 25 m/s once 100 detections are in the window


class LivePipeline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_live_pipeline")
        cls.lock = threading.Lock()
        cls.states, cls.commands, cls.diag, cls.diag_level = [], [], {}, {}
        cls.publish_lead = True
        cls.publish_cruise = True
        cls.lead = None  # (distance_m, rel_speed_mps) or None: "no lead"
        rospy.Subscriber("/middleway/state", MiddlewayState, cls.on_state, queue_size=100)
        rospy.Subscriber("/car/cruise/accel_cmd", AccelCommand, cls.on_cmd, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diag, queue_size=100)
        cls.pub_state = rospy.Publisher("/car/state", VehicleState, queue_size=10)
        cls.pub_cruise = rospy.Publisher("/car/cruise", CruiseState, queue_size=10)
        cls.pub_lead = rospy.Publisher("/car/lead", LeadVehicle, queue_size=10)
        cls.pub_vsl = rospy.Publisher("/vsl/state", VslState, queue_size=10)
        cls.pub_radar = rospy.Publisher("/car/radar/tracks", RadarTracks, queue_size=10)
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
                cls.diag_level[st.name] = (st.level, st.message)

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
            if k % 2 == 0:
                if cls.publish_lead:
                    l = LeadVehicle()
                    l.header.stamp = now
                    if cls.lead is None:
                        l.valid = False
                        l.distance_m = 252.0
                    else:
                        l.valid = True
                        l.distance_m, l.rel_speed_mps = cls.lead
                    cls.pub_lead.publish(l)
                r = RadarTracks()
                r.header.stamp = now
                r.tracks = [RadarTrack(index=3, valid=True, long_dist_m=60.0, lat_dist_m=3.5,
                                       rel_speed_mps=TRACK_REL_MPS, rel_accel_mps2=0.0, score=90.0)]
                cls.pub_radar.publish(r)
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

    def wait_for(self, predicate, timeout=8.0):
        t0 = time.time()
        while time.time() - t0 < timeout:
            states = self.latest()
            if states and all(predicate(s) for s in states):
                return states
            time.sleep(0.1)
        self.fail("condition not reached; last state: %s" % (self.latest()[-1:],))

    def diag_of(self, suffix, predicate=lambda values, level, message: True, timeout=6.0):
        """(name, values, (level, message)) of the newest status ending in suffix that satisfies
        predicate, waiting for it (the updater publishes about once a second)."""
        t0 = time.time()
        found = None
        while time.time() - t0 < timeout:
            with self.lock:
                found = [(n, v, self.diag_level[n]) for n, v in self.diag.items() if n.endswith(suffix)]
            if found and predicate(found[0][1], *found[0][2]):
                return found[0]
            time.sleep(0.2)
        self.fail("no diagnostics ending in %r as expected; last: %s" % (suffix, found))

    def test_1_reconfigure_reaches_the_laws_of_each_stage(self):
        # Normal: v_des = set speed 21, ramp settled, u = 0.8 (21 - 20)
        self.wait_for(lambda s: s.mode == MiddlewayState.MODE_NORMAL and abs(s.u_mps2 - 0.8) < 1e-6)
        dynamic_reconfigure.client.Client("/speed_controller", timeout=10).update_configuration({"kp": 0.4})
        self.wait_for(lambda s: abs(s.u_nom_mps2 - 0.4) < 1e-6 and abs(s.u_mps2 - 0.4) < 1e-6)
        dynamic_reconfigure.client.Client("/speed_selector", timeout=10).update_configuration({"v_cap_mps": 20.5})
        self.wait_for(lambda s: abs(s.v_des_mps - 20.5) < 1e-9)
        self.wait_for(lambda s: abs(s.u_mps2 - 0.4 * 0.5) < 1e-6)  # after the ramp came down
        # the estimator: one track at 20 Hz, 5 s window -> ~100 detections, v_pr = 25 valid;
        # a 2 s window holds ~40 < 100: v_pr becomes none
        self.wait_for(lambda s: s.v_pr_valid and abs(s.v_pr_mps - (V_EGO + TRACK_REL_MPS)) < 1e-9, timeout=10.0)
        dynamic_reconfigure.client.Client("/prevailing_speed_estimator", timeout=10).update_configuration(
            {"window_s": 2.0})
        self.wait_for(lambda s: not s.v_pr_valid and 25 <= s.num_observations <= 60)
        dynamic_reconfigure.client.Client("/prevailing_speed_estimator", timeout=10).update_configuration(
            {"window_s": 5.0})
        dynamic_reconfigure.client.Client("/speed_controller", timeout=10).update_configuration({"kp": 0.8})
        dynamic_reconfigure.client.Client("/speed_selector", timeout=10).update_configuration({"v_cap_mps": 32.0})
        self.wait_for(lambda s: abs(s.u_mps2 - 0.8) < 1e-6)
        self.wait_for(lambda s: s.v_pr_valid, timeout=10.0)

    def test_2_bad_reconfigure_is_refused_and_the_old_config_kept(self):
        ctl = dynamic_reconfigure.client.Client("/speed_controller", timeout=10)
        self.wait_for(lambda s: abs(s.u_mps2 - 0.8) < 1e-6)
        result = ctl.update_configuration({"kp": float("nan")})
        self.assertEqual(result["kp"], 0.8)  # the request was reverted
        self.assertEqual(rospy.get_param("/speed_controller/kp"), 0.8)
        time.sleep(0.5)
        self.wait_for(lambda s: abs(s.u_mps2 - 0.8) < 1e-6)  # the laws still use kp 0.8
        # a rule across parameters: both in range, min above max
        est = dynamic_reconfigure.client.Client("/prevailing_speed_estimator", timeout=10)
        result = est.update_configuration({"min_long_dist_m": 45.0, "max_long_dist_m": 40.0})
        self.assertEqual((result["min_long_dist_m"], result["max_long_dist_m"]), (1.0, 200.0))
        _, ctl_diag, _ = self.diag_of("speed controller", lambda v, *_: v["reconfigures_refused"] != "0")
        self.assertEqual(ctl_diag["reconfigures_refused"], "1")
        self.assertIn("parameter 'kp' = nan", ctl_diag["last_reconfigure_refused"])
        _, est_diag, _ = self.diag_of("prevailing speed", lambda v, *_: v["reconfigures_refused"] != "0")
        self.assertEqual(est_diag["reconfigures_refused"], "1")
        self.assertIn("min_long_dist_m (45) must be below max_long_dist_m (40)", est_diag["last_reconfigure_refused"])
        self.wait_for(lambda s: s.v_pr_valid, timeout=10.0)  # the radar rule still counts the track

    def test_3_stale_lead_holds_back_and_is_not_cbf(self):
        self.wait_for(lambda s: s.u_mps2 > 0.5 and not s.stale_lead and not s.hold_back)
        type(self).publish_lead = False
        try:
            states = self.wait_for(lambda s: s.stale_lead and s.hold_back)
            for s in states:
                self.assertEqual(s.u_safe_mps2, 0.0)
                self.assertEqual(s.u_mps2, 0.0)
                self.assertEqual(s.mode, MiddlewayState.MODE_NORMAL)  # no lead acts on us: not CBF
                self.assertIn("lead information", s.hold_back_reason)
                self.assertFalse(s.lead_valid)
            _, values, (level, message) = self.diag_of(
                "speed controller", lambda v, level, message: level == DiagnosticStatus.WARN)
            self.assertIn("holding back", message)
            self.assertEqual(values["hold_back"], "True")
        finally:
            type(self).publish_lead = True
        self.wait_for(lambda s: not s.stale_lead and not s.hold_back and s.hold_back_reason == ""
                      and abs(s.u_mps2 - 0.8) < 1e-6)

    def test_4_forward_collision_warning(self):
        self.wait_for(lambda s: not s.fcw and s.fcw_reason == "")
        # a car 15 m/s slower appears 30 m ahead: the barrier asks -8.75 m/s^2 (a cut-in), and
        # a contact comes in 3.2 s even at -3.5 m/s^2 (< 6 s)
        type(self).lead = (30.0, -15.0)
        try:
            states = self.wait_for(lambda s: s.fcw)
            self.assertRegex(states[-1].fcw_reason, "^(cut-in|collision in 3.2 s)")
            t0 = time.time()
            time.sleep(0.3)
            with self.lock:
                warned = [c for t, c in self.commands if t > t0]
            self.assertTrue(warned and all(c.fcw for c in warned))
            _, values, (level, message) = self.diag_of(
                "speed controller", lambda v, level, message: level == DiagnosticStatus.ERROR)
            self.assertIn("forward-collision warning", message)
            self.assertGreaterEqual(int(values["fcw_warnings"]), 1)
        finally:
            type(self).lead = None  # gone: the warning clears after its 2 s hold
        self.wait_for(lambda s: not s.fcw, timeout=6.0)
        with self.lock:
            late = [c for t, c in self.commands if t > time.time() - 0.3]
        self.assertTrue(late and not any(c.fcw for c in late))

    def test_5_stale_cruise_means_no_command(self):
        type(self).publish_cruise = False
        self.wait_for(lambda s: s.stale_cruise and not s.command_published
                      and s.mode == MiddlewayState.MODE_DISENGAGED)
        t_stale = time.time()
        time.sleep(0.5)
        with self.lock:
            late = [c for t, c in self.commands if t > t_stale]
        self.assertEqual(late, [])
        type(self).publish_cruise = True
        self.wait_for(lambda s: s.command_published and s.mode == MiddlewayState.MODE_NORMAL)

    def test_6_diagnostics_and_rejections(self):
        _, est, _ = self.diag_of("prevailing speed")
        _, sel, _ = self.diag_of("speed selector")
        _, ctl, _ = self.diag_of("speed controller")
        self.assertEqual(sel["rejected_nonfinite"], "2")  # the two NaN ego speeds
        self.assertEqual(est["rejected_nonfinite"], "2")  # the same two, as the estimator's input
        self.assertGreater(int(ctl["commands_published"]), 100)
        self.assertGreater(int(est["radar_cycles"]), 100)
        self.assertEqual(self.latest()[-1].rejected_nonfinite, 4)  # per consumer, as bags/README.md says


if __name__ == "__main__":
    rostest.rosrun("middleway_controller", "controller_live_pipeline", LivePipeline, sys.argv)
