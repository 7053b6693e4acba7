#!/usr/bin/env python3
"""Writes the middleway_controller input bags: scripted, synthetic scenarios (no recording).

Each bag holds only the controller's inputs (/car/state, /car/cruise, /car/lead,
/car/radar/tracks, /vsl/state) at the car's rates: VehicleState 50 Hz, CruiseState 33 Hz,
LeadVehicle 20 Hz, RadarTracks 20 Hz (16 tracks per cycle, the TSS2 radar's cycle) and
VslState 1 Hz (gps2vsl publishes per GPS fix; 1 Hz is the deployed head2vsl rate).
Header stamps equal the bag time, starting at T0 = 1000 s.

Usage (Debian's python, with the workspace's messages on the path):
    source scripts/env.sh && source devel/setup.bash
    /usr/bin/python3 bags/controller_make_bags.py [--out bags]
The rostests in src/middleway_controller/test/ replay bags/controller_scenario.bag and
bags/controller_radar_rules.bag and check the expectations listed in bags/README.md.
"""
import argparse
import math
import os
import sys

import rosbag
import rospy
from can_to_ros.msg import CruiseState, LeadVehicle, RadarTrack, RadarTracks, VehicleState
from gps2vsl.msg import VslState

T0 = 1000.0
MPH = VslState.MPS_PER_MPH  # m/s per mph, from the message constant

# --- the controller_scenario timeline (seconds after T0); bags/README.md explains it ---
ENGAGE_S = 5.0          # driver engages; outside the corridor -> Normal
CORRIDOR_S = 15.0       # enters the corridor, VSL 50 mph valid -> VSL (traffic at 22 m/s)
FAST_TRAFFIC_S = 30.0   # traffic speeds up to 28/29/30 m/s -> Middleway once v_pr - 4 > limit
CUT_IN_S = 42.0         # a vehicle cuts in 30 m ahead, 1 m/s slower -> CBF
LEAD_GONE_S = 52.0      # it leaves; the radar goes silent -> v_pr none -> VSL
VSL_LOST_S = 56.0       # last VslState; stale after 3 s -> Normal
EGO_LOST_S = 62.0       # last VehicleState; stale -> no command
END_S = 64.0

POSTED_LIMIT_MPS = 50 * MPH
SET_SPEED_EARLY_MPS = 27.0   # set speed until FAST_TRAFFIC_S
SET_SPEED_MPS = 31.0         # raised by the driver at FAST_TRAFFIC_S
NAN_EGO_TIMES_S = (20.0, 20.5, 21.0)   # VehicleState with NaN speed (rejected, counted)
NAN_TRACK_TIME_S = 22.0                # one radar track with NaN relative speed


def ego_speed_mps(t):
    """Scripted ego speed (open loop): held per segment, linear 2 s transitions."""
    points = [(0.0, 20.0), (ENGAGE_S, 20.0), (ENGAGE_S + 2, 26.0), (CORRIDOR_S, 26.0),
              (CORRIDOR_S + 2, 21.35), (FAST_TRAFFIC_S, 21.35), (FAST_TRAFFIC_S + 2, 24.0),
              (END_S, 24.0)]
    for (t_a, v_a), (t_b, v_b) in zip(points, points[1:]):
        if t_a <= t <= t_b:
            return v_a + (v_b - v_a) * (t - t_a) / (t_b - t_a) if t_b > t_a else v_b
    return points[-1][1]


def traffic_speeds_mps(t):
    """Absolute speeds of the three vehicles the radar follows in the next lanes."""
    if t < FAST_TRAFFIC_S:
        return [21.0, 22.0, 23.0]  # v_pr 22 (all faster than the ego after 17 s): 22 - 4 < limit
    return [28.0, 29.0, 30.0]      # v_pr 29: 29 - 4 = 25 > 22.35 -> Middleway, v_mid 25


def lead_gap_m(t):
    """The cut-in vehicle: 30 m at CUT_IN_S, 1 m/s slower than the ego."""
    return 30.0 - 1.0 * (t - CUT_IN_S)


def stamp(t):
    return rospy.Time.from_sec(T0 + t)


def vehicle_state(t, speed):
    m = VehicleState()
    m.header.stamp = stamp(t)
    m.speed_mps = speed
    for w in ("fl", "fr", "rl", "rr"):
        setattr(m, "wheel_speed_%s_mps" % w, speed)
    m.drive_mode = VehicleState.DRIVE_MODE_NORMAL
    m.gas_released = True
    return m


def cruise_state(t):
    m = CruiseState()
    m.header.stamp = stamp(t)
    m.main_on = True
    engaged = t >= ENGAGE_S
    m.engaged = engaged
    m.cruise_state = 8 if engaged else 1
    m.controls_allowed = engaged
    m.set_speed_mps = SET_SPEED_MPS if t >= FAST_TRAFFIC_S else SET_SPEED_EARLY_MPS
    return m


def lead_vehicle(t):
    m = LeadVehicle()
    m.header.stamp = stamp(t)
    if CUT_IN_S <= t < LEAD_GONE_S:
        m.valid = True
        m.distance_m = lead_gap_m(t)
        m.rel_speed_mps = -1.0
    else:
        m.valid = False
        m.distance_m = 252.0  # the DBC's no-lead value
        m.rel_speed_mps = 0.0
    return m


def radar_tracks(t):
    m = RadarTracks()
    m.header.stamp = stamp(t)
    v_ego = ego_speed_mps(t)
    speeds = traffic_speeds_mps(t)
    for i in range(16):
        tr = RadarTrack()
        tr.index = i
        tr.score = float("nan")
        tr.rel_accel_mps2 = float("nan")
        if i < len(speeds):
            tr.valid = True
            tr.long_dist_m = 40.0 + 25.0 * i
            tr.lat_dist_m = 3.6 if i % 2 == 0 else -3.6
            tr.rel_speed_mps = speeds[i] - v_ego
            if abs(t - NAN_TRACK_TIME_S) < 1e-6 and i == 0:
                tr.rel_speed_mps = float("nan")
        elif i == 3 and CUT_IN_S <= t < LEAD_GONE_S:
            tr.valid = True  # the cut-in vehicle, slower than the ego: never counted
            tr.long_dist_m = lead_gap_m(t)
            tr.lat_dist_m = 0.2
            tr.rel_speed_mps = -1.0
        elif i == 4:
            tr.valid = False  # a clutter track: VALID clear, fast (would bias v_pr if counted)
            tr.long_dist_m = 60.0
            tr.lat_dist_m = 1.0
            tr.rel_speed_mps = 15.0
        else:
            tr.valid = False
            tr.long_dist_m = 255.0  # no target
        m.tracks.append(tr)
    return m


def vsl_state(t):
    m = VslState()
    m.header.stamp = stamp(t)
    inside = t >= CORRIDOR_S
    m.in_corridor = inside
    m.direction = VslState.DIRECTION_WEST if inside else VslState.DIRECTION_UNKNOWN
    nan = float("nan")
    if inside:
        m.gantry_id = 42
        m.gantry_mile_marker = 60.0
        m.vehicle_mile_marker = 60.1
        m.distance_to_gantry_m = 150.0
        m.posted_limit_mps = POSTED_LIMIT_MPS
        m.posted_limit_mph = 50.0
        m.valid = True
        m.age_s = 2.0
        m.invalid_reason = ""
    else:
        m.gantry_id = -1
        m.gantry_mile_marker = m.vehicle_mile_marker = m.distance_to_gantry_m = nan
        m.posted_limit_mps = m.posted_limit_mph = m.age_s = nan
        m.valid = False
        m.invalid_reason = "outside corridor"
    return m


def ticks(rate_hz, t_end, t_start=0.0):
    n = int(round((t_end - t_start) * rate_hz))
    return [t_start + k / rate_hz for k in range(n + 1)]


def write_scenario(path):
    msgs = []
    for t in ticks(50.0, EGO_LOST_S):
        speed = float("nan") if any(abs(t - x) < 1e-6 for x in NAN_EGO_TIMES_S) else ego_speed_mps(t)
        msgs.append((t, "/car/state", vehicle_state(t, speed)))
    for t in ticks(33.0, END_S):
        msgs.append((t, "/car/cruise", cruise_state(t)))
    for t in ticks(20.0, END_S):
        msgs.append((t, "/car/lead", lead_vehicle(t)))
    for t in ticks(20.0, LEAD_GONE_S):
        if t < LEAD_GONE_S:
            msgs.append((t, "/car/radar/tracks", radar_tracks(t)))
    for t in ticks(1.0, VSL_LOST_S):
        msgs.append((t, "/vsl/state", vsl_state(t)))
    msgs.sort(key=lambda m: (m[0], m[1]))
    with rosbag.Bag(path, "w", compression=rosbag.Compression.BZ2) as bag:
        for t, topic, msg in msgs:
            bag.write(topic, msg, stamp(t))
    return len(msgs)


# --- the controller_radar_rules timeline: the track validity rule, the 100-detection threshold
# in time, a drive-mode change and a gap in the ego speed ---
RR_END_S = 30.0
RR_FAST_FROM_S = 2.0      # the only valid faster vehicle appears (30 m/s, 60 m ahead)
RR_ECO_S = 15.0           # the driver selects eco: offset 6
RR_EGO_GAP = (20.0, 21.0) # no VehicleState in between (stale ego), resumes at 21 s
RR_EGO_MPS = 24.0
RR_LIMIT_MPS = 55 * MPH   # 24.587 m/s
RR_SET_MPS = 33.0


def rr_radar_tracks(t):
    m = RadarTracks()
    m.header.stamp = stamp(t)
    for i in range(16):
        tr = RadarTrack()
        tr.index = i
        tr.score = 60.0
        tr.rel_accel_mps2 = 0.0
        tr.valid = False
        tr.long_dist_m = 255.0
        tr.lat_dist_m = 0.0
        tr.rel_speed_mps = 0.0
        if i == 0 and t >= RR_FAST_FROM_S - 1e-9:
            tr.valid, tr.long_dist_m, tr.lat_dist_m, tr.rel_speed_mps = True, 60.0, 3.6, 30.0 - RR_EGO_MPS
            tr.new_track = abs(t - RR_FAST_FROM_S) < 1e-9
        # fast clutter that a rule-less estimator (the deployment's) would count: +15 m/s
        elif i == 5:
            tr.valid, tr.long_dist_m, tr.lat_dist_m, tr.rel_speed_mps = False, 50.0, 1.0, 15.0
            tr.score = 10.0  # VALID clear and a low score: not held by the openpilot rule
        elif i == 6:
            tr.valid, tr.long_dist_m, tr.lat_dist_m, tr.rel_speed_mps = True, 230.0, 0.0, 15.0  # beyond 200 m
        elif i == 7:
            tr.valid, tr.long_dist_m, tr.lat_dist_m, tr.rel_speed_mps = True, 40.0, 20.0, 15.0  # 20 m to the side
        elif i == 8:
            tr.valid, tr.long_dist_m, tr.lat_dist_m, tr.rel_speed_mps = True, 0.4, 0.0, 15.0   # closer than 1 m
        m.tracks.append(tr)
    return m


def write_radar_rules(path):
    msgs = []
    for t in ticks(50.0, RR_END_S):
        if RR_EGO_GAP[0] < t < RR_EGO_GAP[1] - 1e-9:
            continue
        s = vehicle_state(t, RR_EGO_MPS)
        s.drive_mode = VehicleState.DRIVE_MODE_ECO if t >= RR_ECO_S else VehicleState.DRIVE_MODE_SPORT
        msgs.append((t, "/car/state", s))
    for t in ticks(33.0, RR_END_S):
        c = CruiseState()
        c.header.stamp = stamp(t)
        c.main_on = c.engaged = c.controls_allowed = True
        c.cruise_state = 8
        c.set_speed_mps = RR_SET_MPS
        msgs.append((t, "/car/cruise", c))
    for t in ticks(20.0, RR_END_S):
        l = LeadVehicle()
        l.header.stamp = stamp(t)
        l.valid, l.distance_m = False, 252.0
        msgs.append((t, "/car/lead", l))
        msgs.append((t, "/car/radar/tracks", rr_radar_tracks(t)))
    for t in ticks(1.0, RR_END_S):
        v = VslState()
        v.header.stamp = stamp(t)
        v.in_corridor, v.valid = True, True
        v.direction = VslState.DIRECTION_EAST
        v.gantry_id, v.gantry_mile_marker, v.vehicle_mile_marker, v.distance_to_gantry_m = 7, 55.0, 54.9, 160.0
        v.posted_limit_mps, v.posted_limit_mph, v.age_s = RR_LIMIT_MPS, 55.0, 1.0
        msgs.append((t, "/vsl/state", v))
    msgs.sort(key=lambda m: (m[0], m[1]))
    with rosbag.Bag(path, "w", compression=rosbag.Compression.BZ2) as bag:
        for t, topic, msg in msgs:
            bag.write(topic, msg, stamp(t))
    return len(msgs)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, writer in (("controller_scenario.bag", write_scenario), ("controller_radar_rules.bag", write_radar_rules)):
        path = os.path.join(args.out, name)
        n = writer(path)
        print("wrote %s: %d messages, %.2f MB" % (path, n, os.path.getsize(path) / 1e6))
    return 0


if __name__ == "__main__":
    sys.exit(main())
