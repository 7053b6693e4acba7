#!/usr/bin/python3
"""rostest: MiddlewayPipeline (the Python binding of the ROS-free chain) gives the same modes
and commands as the nodelet chain (estimator, selector, controller in one manager) on a bag.

The nodelets take messages from several topics whose relative order on the wire is not fixed,
and read ros::Time::now(); so that both sides see the same sequence, this node plays the
bag's inputs in lockstep (middleway_common.lockstep: /clock = the message's header stamp, a
barrier on ClockProbe in the chain's manager, the message, then the chain's output of it:
/middleway/prevailing_speed for a radar cycle, /middleway/state for an ego speed).
The same sequence goes through one MiddlewayPipeline. Every cycle state must agree:
mode, command published, u and v_des within 1e-9, the stale flags, the forward-collision
warning (fcw, the command's chime flag, and its reason) and hold-back (and its reason).
(~bag: the bag.)
"""
import math
import sys
import time
import unittest

import rosbag
import rospy
import rostest
from can_to_ros.msg import CruiseState, LeadVehicle, RadarTracks, VehicleState
from gps2vsl.msg import VslState
from middleway_controller.msg import MiddlewayState, PrevailingSpeed
from middleway_common.lockstep import LockstepReplay
from middleway_controller.pipeline import DriveMode, Pipeline, RadarTrack

TOL = 1e-9
INPUTS = {"/car/state": VehicleState, "/car/cruise": CruiseState, "/car/lead": LeadVehicle,
          "/car/radar/tracks": RadarTracks, "/vsl/state": VslState}
# The committed bags keep the lead fresh and never close in on it, so neither hold-back nor the
# forward-collision warning would happen in them and their comparison would be vacuous. Both
# sides therefore get the bag with two edits (the same input stream to both): the lead
# messages dropped for 2 s (after lead_max_age_s 0.5 s the chain holds back), then for 3 s a
# lead 5 m ahead closing at 8 m/s (under full ACC braking, 3.5 m/s^2, the closing speed is
# gone only after 8^2 / (2 * 3.5) = 9.1 m > 5 m: a contact is predicted, the warning must
# come). Seconds after the bag's first stamp; both bags are engaged from 5 s to at least 30 s.
LEAD_DROPPED_S = (12.0, 14.0)
CLOSE_LEAD_S = (22.0, 25.0)
CLOSE_LEAD_GAP_M = 5.0
CLOSE_LEAD_REL_SPEED_MPS = -8.0


def tracks_of(msg):
    out = []
    for x in msg.tracks:
        o = RadarTrack()
        o.index, o.valid, o.new_track = x.index, x.valid, x.new_track
        o.long_dist_m, o.lat_dist_m, o.rel_speed_mps, o.score = x.long_dist_m, x.lat_dist_m, x.rel_speed_mps, x.score
        out.append(o)
    return out


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or abs(a - b) <= TOL or a == b


class PipelineEqualsNodelets(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("pipeline_equals_nodelets")
        cls.live_states, cls.live_pr, cls.watchdog_states = {}, set(), 0

        def on_state(m):
            if math.isnan(m.pipeline_latency_s):
                cls.watchdog_states += 1
            else:
                cls.live_states[m.header.stamp] = m
        replay = cls.replay = LockstepReplay(INPUTS)
        replay.watch("/middleway/state", MiddlewayState, on_state)
        replay.watch("/middleway/prevailing_speed", PrevailingSpeed, lambda m: cls.live_pr.add(m.header.stamp))
        replay.wait_for_subscribers()

        pipeline = Pipeline()
        cls.mine = {}
        cls.pipeline_watchdog_states = 0
        t_first = None
        with rosbag.Bag(rospy.get_param("~bag")) as bag:
            for topic, msg, _ in bag.read_messages(topics=replay.topics):
                stamp = msg.header.stamp
                ts = stamp.to_sec()
                t_first = ts if t_first is None else t_first
                if topic == "/car/lead":
                    if LEAD_DROPPED_S[0] <= ts - t_first < LEAD_DROPPED_S[1]:
                        continue
                    if CLOSE_LEAD_S[0] <= ts - t_first < CLOSE_LEAD_S[1]:
                        msg = LeadVehicle(header=msg.header, valid=True, distance_m=CLOSE_LEAD_GAP_M,
                                          rel_speed_mps=CLOSE_LEAD_REL_SPEED_MPS)
                if replay.advance(stamp) and pipeline.watchdog(ts) is not None:
                    cls.pipeline_watchdog_states += 1
                replay.send(topic, msg)
                now_s = replay.now.to_sec()
                if topic == "/car/state":
                    s = pipeline.add_vehicle_state(ts, msg.speed_mps, DriveMode(msg.drive_mode if msg.drive_mode <= 2 else 0),
                                                   now_s)
                    if s is not None:
                        cls.mine[stamp] = s
                        replay.wait(lambda: stamp in cls.live_states)
                elif topic == "/car/radar/tracks":
                    pipeline.add_radar_cycle(ts, tracks_of(msg))
                    replay.wait(lambda: stamp in cls.live_pr)
                elif topic == "/car/cruise":
                    pipeline.add_cruise(ts, msg.controls_allowed, msg.set_speed_mps)
                elif topic == "/car/lead":
                    pipeline.add_lead(ts, msg.valid, msg.distance_m, msg.rel_speed_mps)
                elif topic == "/vsl/state":
                    pipeline.add_vsl(ts, msg.valid, msg.in_corridor, msg.posted_limit_mps)
        replay.barrier()
        time.sleep(0.5)

    def test_every_cycle_agrees(self):
        self.assertGreater(len(self.mine), 1000, "too few ego cycles in the bag")
        self.assertEqual(self.replay.timeouts, 0, "outputs of the nodelet chain that never came")
        self.assertEqual(set(self.mine), set(self.live_states), "cycles on one side only")
        bad = []
        for stamp, s in self.mine.items():
            r = self.live_states[stamp]
            checks = {"mode": int(s.mode) == r.mode,
                      "command_published": s.command_published == r.command_published,
                      "u": (not r.command_published) or same(s.u_mps2, r.u_mps2),
                      "v_des": same(s.v_des_mps, r.v_des_mps),
                      "v_pr": same(s.v_pr_mps, r.v_pr_mps),
                      "v_ramp": same(s.v_ramp_mps, r.v_ramp_mps),
                      "u_safe": same(s.u_safe_mps2, r.u_safe_mps2),
                      "stale": (s.stale_ego, s.stale_cruise, s.stale_radar, s.stale_vsl, s.stale_lead) ==
                               (r.stale_ego, r.stale_cruise, r.stale_radar, r.stale_vsl, r.stale_lead),
                      # the forward-collision warning (also the command's fcw flag) and hold-back
                      "fcw": (s.fcw, s.fcw_reason) == (r.fcw, r.fcw_reason),
                      "hold_back": (s.hold_back, s.hold_back_reason) == (r.hold_back, r.hold_back_reason),
                      "mode_name": s.mode_name == r.mode_name}
            failed = [k for k, ok in checks.items() if not ok]
            if failed:
                bad.append("t=%.3f %s: pipeline mode %d u %.12g v_des %.12g / nodelets mode %d u %.12g v_des %.12g" % (
                    stamp.to_sec(), ",".join(failed), int(s.mode), s.u_mps2, s.v_des_mps, r.mode, r.u_mps2, r.v_des_mps))
        modes = sorted({int(s.mode) for s in self.mine.values()})
        hold_back = sum(1 for s in self.mine.values() if s.hold_back)
        fcw = sum(1 for s in self.mine.values() if s.fcw)
        print("pipeline vs nodelets: %d cycles, %d disagree, modes %s, hold_back %d cycles, fcw %d cycles, "
              "watchdog states live %d / pipeline %d; %d clock probes, %d of them repeated" % (
                  len(self.mine), len(bad), modes, hold_back, fcw, self.watchdog_states,
                  self.pipeline_watchdog_states, self.replay.probes, self.replay.probe_retries), file=sys.stderr)
        self.assertEqual(bad[:10], [])
        self.assertGreater(len(modes), 2, "the bag should exercise several modes")
        # The edits above must have made both states happen (else their comparison is vacuous):
        # 2 s without lead, 0.5 s of it still fresh, ego cycles at 50 Hz: ~75 hold-back cycles; the warning
        # for the close lead and its 2 s hold after it.
        self.assertGreater(hold_back, 20, "too few hold-back cycles: the comparison of hold_back is vacuous")
        self.assertGreater(fcw, 20, "too few warning cycles: the comparison of fcw is vacuous")
        self.assertTrue(any(s.fcw and s.command_published for s in self.mine.values()),
                        "no command carried the warning")


if __name__ == "__main__":
    rostest.rosrun("middleway_controller", "pipeline_equals_nodelets", PipelineEqualsNodelets, sys.argv)
