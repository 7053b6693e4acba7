#!/usr/bin/env python3
"""rostest: the controller stack in replay reproduces the recorded /middleway/state.

The bag (~bag) holds a simulated closed-loop drive: the controller's inputs (/car/state,
/car/cruise, /car/lead, /car/radar/tracks, /vsl/state) and the /middleway/state the stack
published live. This node replays the inputs, in lockstep (middleway_common.lockstep: /clock
= each input's stamp, a barrier on ClockProbe in the chain's manager, the input, then its
output), into middleway_controller's launch file, and compares the new /middleway/state with
the recorded one, message by message (same header.stamp: every cycle is stamped with the
VehicleState that triggered it). The lockstep makes the outcome independent of the machine's
load: paced by the wall clock (rosbag play), a loaded CI machine's chain once ran its ROS
time ahead of the inputs it had read, its watchdog found the ego speed stale and restarted
the controller, and v_ramp then broke the law's ramp by 2.27 m/s. Tolerances (params):
  ~min_matched_share   0.90  recorded cycles that the replay reproduced (same stamp)
  ~min_same_input_cycles 500 reproduced cycles with the recorded inputs (see matched()); the
                             mode, command and v_pr comparisons below are over these
  ~min_mode_agreement  0.98  matched cycles in the same mode
  ~u_p95_mps2          0.05  95th percentile of |u - u_recorded|
  ~u_max_mps2          0.50  largest |u - u_recorded|
  ~v_pr_p95_mps        0.10  95th percentile of |v_pr - v_pr_recorded| (both valid)
  ~min_law_cycles      500   cycles each law must be checked on
Besides the comparison with the recorded state (which the same stack made), the replayed and
the recorded state are checked against the laws evaluated from the recorded inputs by the
independent implementation below (check_laws), to 1e-6.
"""
import bisect
import math
import sys
import time
import unittest

import rosbag
import rospy
import rostest
from can_to_ros.msg import CruiseState, LeadVehicle, RadarTracks, VehicleState
from gps2vsl.msg import VslState
from middleway_common.lockstep import LockstepReplay
from middleway_controller.msg import MiddlewayState, PrevailingSpeed


# The laws, written here independently of middleway_controller (its code is what is under
# test): the paper's selector and CBF, the deployment's gains. v_mid = min(max(v_pr - v_offset,
# v_vsl), v_max); v_ramp follows v_des at most RAMP_UP/RAMP_DOWN m/s per s; u_nom = KP (v_ramp - v);
# u_tg = K/T_MIN (s - (T_MIN v + S_MIN)) + (v_l - v)/T_MIN with v_l = v + the radar's relative
# speed; u = min(u_nom, u_safe), checked only where nothing else acts on it (see check_laws).
OFFSET_MPS = {0: 4.0, 1: 2.0, 2: 6.0}  # VehicleState.drive_mode normal, sport, eco (the paper: 4 and 2 m/s)
V_MAX_MPS = 32.0
KP = 0.8
RAMP_UP_MPS2, RAMP_DOWN_MPS2 = 1.5, 2.0
CBF_K, CBF_T_MIN_S, CBF_S_MIN_M = 0.1, 2.0, 15.0
NOMINAL_MIN_MPS2, NOMINAL_MAX_MPS2 = -3.0, 1.5  # the deployment's clamp of the P command: laws checked inside it
JERK_MPS3 = 5.0
MODE_VSL, MODE_MIDDLEWAY, MODE_CBF = 2, 3, 4
SAME_INPUTS = ("engaged", "v_pr_valid", "num_observations", "vsl_valid", "lead_valid", "stale_ego", "stale_cruise",
               "stale_radar", "stale_vsl", "stale_lead")
EXACT = 1e-6
INPUTS = {"/car/state": VehicleState, "/car/cruise": CruiseState, "/car/lead": LeadVehicle,
          "/car/radar/tracks": RadarTracks, "/vsl/state": VslState}


def same_inputs(r, l):
    """The replay delivered this cycle's inputs as recorded: same flags, radar observation count
    and the same lead measurement (its age; NaN on both when none)."""
    if not all(getattr(r, f) == getattr(l, f) for f in SAME_INPUTS):
        return False
    a, b = r.lead_age_s, l.lead_age_s
    return (math.isnan(a) and math.isnan(b)) or abs(a - b) < EXACT  # the laws are evaluated on the same doubles: only rounding may differ


class Inputs:
    """The controller's recorded inputs, looked up by time: /car/state by the cycle's stamp (each
    cycle is triggered by one), /car/lead and /vsl/state as the newest at or before a time."""

    def __init__(self, bag):
        self.car, self.lead, self.vsl = {}, [], []
        for topic, m, _ in bag.read_messages(topics=["/car/state", "/car/lead", "/vsl/state"]):
            if topic == "/car/state":
                self.car[round(m.header.stamp.to_sec(), 6)] = m
            else:
                (self.lead if topic == "/car/lead" else self.vsl).append(m)
        self.car_index = {k: i for i, k in enumerate(sorted(self.car))}  # to tell consecutive cycles
        self.lead.sort(key=lambda m: m.header.stamp.to_sec())
        self.vsl.sort(key=lambda m: m.header.stamp.to_sec())
        self.lead_t = [m.header.stamp.to_sec() for m in self.lead]
        self.vsl_t = [m.header.stamp.to_sec() for m in self.vsl]

    @staticmethod
    def newest(times, msgs, t):
        i = bisect.bisect_right(times, t + 1e-6) - 1
        return msgs[i] if i >= 0 else None


def check_laws(states, inputs):
    """Largest disagreement of each law over the cycles where it applies, and how many cycles."""
    err = {k: [0.0, 0] for k in ("v_mid", "mode_vsl_middleway", "v_ramp", "u_nom", "u_tg", "u_safe_bound",
                                  "mode_cbf", "u")}

    def note(key, e):
        err[key][0] = max(err[key][0], e)
        err[key][1] += 1

    prev = None
    for s in sorted(states, key=lambda m: m.header.stamp.to_sec()):
        t = s.header.stamp.to_sec()
        car = inputs.car.get(round(t, 6))
        if car is None or not s.engaged:
            prev = None
            continue
        v = car.speed_mps
        vsl = inputs.newest(inputs.vsl_t, inputs.vsl, t)
        v_pr = s.v_pr_mps if s.v_pr_valid else 0.0  # the estimator's output is the selector's input
        if vsl is not None and vsl.valid and s.vsl_valid:
            v_mid = min(max(v_pr - OFFSET_MPS[car.drive_mode], vsl.posted_limit_mps), V_MAX_MPS)
            note("v_mid", abs(v_mid - s.v_mid_mps))
            if s.mode in (MODE_VSL, MODE_MIDDLEWAY):
                faster = s.v_pr_valid and v_pr - OFFSET_MPS[car.drive_mode] > vsl.posted_limit_mps
                note("mode_vsl_middleway", float((s.mode == MODE_MIDDLEWAY) != faster))
        u_nom = KP * (s.v_ramp_mps - v)
        in_nominal = NOMINAL_MIN_MPS2 <= u_nom <= NOMINAL_MAX_MPS2
        if in_nominal:
            note("u_nom", abs(u_nom - s.u_nom_mps2))
        u_tg = math.inf
        fresh_lead = s.lead_valid and not s.lead_stale_propagated and not s.stale_lead and \
            not getattr(s, "hold_back", False) and math.isfinite(s.lead_age_s)
        if fresh_lead:
            lead = inputs.newest(inputs.lead_t, inputs.lead, t - s.lead_age_s)
            if lead is not None and lead.valid:
                v_l = v + lead.rel_speed_mps
                u_tg = CBF_K / CBF_T_MIN_S * (lead.distance_m - (CBF_T_MIN_S * v + CBF_S_MIN_M)) + (v_l - v) / CBF_T_MIN_S
                note("u_tg", abs(u_tg - s.u_tg_mps2))
                note("u_safe_bound", max(0.0, s.u_safe_mps2 - u_tg))  # other barriers may only lower it
        # The ramp and the jerk limit relate consecutive cycles: a cycle this checker did not
        # receive would break the pair, so only pairs of consecutive /car/state stamps count.
        consecutive = prev is not None and \
            inputs.car_index[round(t, 6)] == inputs.car_index.get(round(prev.header.stamp.to_sec(), 6), -9) + 1
        if consecutive and in_nominal and (fresh_lead or not s.lead_valid):
            dt = t - prev.header.stamp.to_sec()
            # Towards this cycle's v_des, or the previous one's: in replay the selector's newest
            # v_des may reach the controller after the cycle's vehicle state (message timing).
            ramp = [prev.v_ramp_mps + min(max(v_des - prev.v_ramp_mps, -RAMP_DOWN_MPS2 * dt), RAMP_UP_MPS2 * dt)
                    for v_des in (s.v_des_mps, prev.v_des_mps)]
            note("v_ramp", min(abs(r - s.v_ramp_mps) for r in ramp))
            note("mode_cbf", float((s.mode == MODE_CBF) != (s.u_safe_mps2 < u_nom)))
            u = min(u_nom, s.u_safe_mps2)
            # Only where neither the clamp nor the jerk limit can act: there u is the law's.
            if NOMINAL_MIN_MPS2 <= u <= NOMINAL_MAX_MPS2 and abs(u - prev.u_mps2) <= JERK_MPS3 * dt - 1e-9:
                note("u", abs(u - s.u_mps2))
        prev = s
    return err


def p95(values):
    v = sorted(values)
    return v[int(0.95 * (len(v) - 1))] if v else 0.0


class Regression(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("regression_check", anonymous=True)
        cls.live, cls.live_pr = {}, set()
        replay = cls.replay = LockstepReplay(INPUTS)
        replay.watch("/middleway/state", MiddlewayState,
                     lambda m: cls.live.__setitem__(round(m.header.stamp.to_sec(), 6), m))
        replay.watch("/middleway/prevailing_speed", PrevailingSpeed, lambda m: cls.live_pr.add(m.header.stamp))
        replay.wait_for_subscribers()
        cls.recorded = {}
        with rosbag.Bag(rospy.get_param("~bag")) as bag:
            for _, m, _ in bag.read_messages(topics=["/middleway/state"]):
                cls.recorded[round(m.header.stamp.to_sec(), 6)] = m
            cls.inputs = Inputs(bag)
            for topic, msg, _ in bag.read_messages(topics=replay.topics):
                replay.send(topic, msg)
                key, stamp = round(msg.header.stamp.to_sec(), 6), msg.header.stamp
                if topic == "/car/state":
                    replay.wait(lambda: key in cls.live)
                elif topic == "/car/radar/tracks":
                    replay.wait(lambda: stamp in cls.live_pr)
        replay.barrier()
        time.sleep(0.5)
        m = [(r, cls.live[k]) for k, r in cls.recorded.items() if k in cls.live]
        reproduced = len(m)
        m = [(r, l) for r, l in m if same_inputs(r, l)]
        du = [abs(a.u_mps2 - b.u_mps2) for a, b in m if a.command_published and b.command_published]
        dv = [abs(a.v_pr_mps - b.v_pr_mps) for a, b in m if a.v_pr_valid and b.v_pr_valid]
        print(f"regression: {reproduced}/{len(cls.recorded)} cycles reproduced, {len(m)} with the recorded inputs: modes agree "
              f"{sum(a.mode == b.mode for a, b in m) / max(1, len(m)):.4f}, |du| p95 {p95(du):.4f} max "
              f"{max(du) if du else 0:.4f} m/s^2, |dv_pr| p95 {p95(dv):.4f} m/s", file=sys.stderr)

    def reproduced(self):
        return [(r, self.live[k]) for k, r in self.recorded.items() if k in self.live]

    def matched(self):
        """Cycles whose inputs the replay delivered as in the recording: the same validity and
        staleness flags, the same number of radar observations and the same lead measurement. The
        lockstep replay delivers the inputs in the bag's order, which is the recorder's, not
        necessarily the order in which the live chain read them; a cycle whose inputs came in a
        different order says nothing about the laws, which check_laws covers on every cycle anyway."""
        return [(r, l) for r, l in self.reproduced() if same_inputs(r, l)]

    def test_recorded_cycles_are_reproduced(self):
        self.assertGreater(len(self.recorded), 1000, "the bag holds too few /middleway/state")
        self.assertEqual(self.replay.timeouts, 0, "inputs whose output never came")
        share = len(self.reproduced()) / len(self.recorded)
        self.assertGreaterEqual(share, rospy.get_param("~min_matched_share", 0.90),
                                f"{len(self.reproduced())} of {len(self.recorded)} cycles reproduced")
        self.assertGreaterEqual(len(self.matched()), rospy.get_param("~min_same_input_cycles", 500),
                                "too few cycles with the recorded inputs to compare")

    def test_modes_agree(self):
        m = self.matched()
        self.assertTrue(m)
        agree = sum(a.mode == b.mode for a, b in m) / len(m)
        self.assertGreaterEqual(agree, rospy.get_param("~min_mode_agreement", 0.98))
        self.assertGreater(len({a.mode for a, _ in m}), 1, "a regression bag should exercise more than one mode")

    def test_commands_agree(self):
        d = [abs(a.u_mps2 - b.u_mps2) for a, b in self.matched() if a.command_published and b.command_published]
        self.assertTrue(d)
        self.assertLessEqual(p95(d), rospy.get_param("~u_p95_mps2", 0.05))
        self.assertLessEqual(max(d), rospy.get_param("~u_max_mps2", 0.5))

    def assert_laws(self, states, what):
        err = check_laws(states, self.inputs)
        print(f"laws on the {what} state: " + ", ".join(f"{k} max {e:.2g} over {n}" for k, (e, n) in err.items()),
              file=sys.stderr)
        for key, (e, n) in err.items():
            self.assertGreaterEqual(n, rospy.get_param("~min_law_cycles", 500), f"{what}: {key} checked on {n} cycles only")
            self.assertLessEqual(e, EXACT, f"{what}: {key} off the law by {e:.6g} (over {n} cycles)")

    def test_replayed_state_follows_the_laws(self):
        """The stack under test, against the laws evaluated from the recorded inputs (not from
        the recorded state, which the same stack made)."""
        self.assert_laws(list(self.live.values()), "replayed")

    def test_recorded_state_follows_the_laws(self):
        """The reference bag itself: a bag recorded by a broken stack must not become the reference."""
        self.assert_laws(list(self.recorded.values()), "recorded")

    def test_prevailing_speed_agrees(self):
        d = [abs(a.v_pr_mps - b.v_pr_mps) for a, b in self.matched() if a.v_pr_valid and b.v_pr_valid]
        self.assertTrue(d, "v_pr never valid in the bag")
        self.assertLessEqual(p95(d), rospy.get_param("~v_pr_p95_mps", 0.10))


if __name__ == "__main__":
    rostest.rosrun("middleway_sim", "regression_check", Regression, sys.argv)
