#!/usr/bin/python3
"""rostest: the MarkerArray and tf that DriveMarkersNodelet makes from a bag follow from the
bag's data (counts, frames, colours, texts, positions)."""
import csv
import math
import os
import sys
import time
import unittest

import rosbag
import rospy
import rostest
import tf2_ros
from visualization_msgs.msg import Marker, MarkerArray

PKG = "vsl_viz"
PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GPS2VSL_DATA_DIR = os.path.join(PKG_DIR, "..", "gps2vsl", "data")
MPH = 3600.0 / 1609.344
# The palette of include/vsl_viz/drive_scene.h.
FASTER = (0.10, 0.80, 0.25, 0.9)
SLOWER = (0.20, 0.45, 1.00, 0.9)
LEAD = (1.00, 0.10, 0.80, 1.0)
ACTIVE_GANTRY = (0.95, 0.85, 0.10, 1.0)
OTHER_GANTRY = (0.60, 0.60, 0.60, 1.0)
MODE_NAMES = ["Disengaged", "Normal", "VSL", "Middleway", "CBF"]
FRAMES = {"tracks": "radar", "track_labels": "radar", "lead": "radar", "gantries": "map",
          "gantry_labels": "map", "road": "map", "ego": "base_link", "panel": "base_link",
          "fcw": "base_link", "hold_back": "base_link"}


def rgba(m):
    return tuple(round(x, 2) for x in (m.color.r, m.color.g, m.color.b, m.color.a))


def speed_line(name, v, valid):
    if not valid or not math.isfinite(v):
        return f"{name:<5} --"
    return f"{name:<5} {v:.1f} m/s  {v * MPH:.0f} mph"


def paper_rule(s):
    """The paper's mode by hand: ego speed against the posted limit, 1 mph tolerance."""
    tol = 0.44704
    if not s.vsl_valid or not math.isfinite(s.v_vsl_mps):
        return "--"
    if s.v_ego_mps < s.v_vsl_mps - tol:
        return "CBF-Mode"
    return "Middleway-Mode" if s.v_ego_mps > s.v_vsl_mps + tol else "VSL-Mode"


def panel_text(s):
    text = MODE_NAMES[s.mode]
    if s.mode != 0 and not s.engaged:
        text += " (not engaged)"
    lines = [text] + (["paper rule: " + paper_rule(s)] if s.engaged else [])
    lines += [speed_line("v_vsl", s.v_vsl_mps, s.vsl_valid), speed_line("v_pr", s.v_pr_mps, s.v_pr_valid),
              speed_line("v_des", s.v_des_mps, True), speed_line("v", s.v_ego_mps, True)]
    if s.hold_back:
        lines.append("HOLD BACK: " + (s.hold_back_reason or "lead data"))
    return "\n".join(lines)


class DriveMarkersFromBag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # Subscribe first, then read the bag: on a loaded machine reading it takes seconds, and
        # the node's first arrays (Disengaged, Normal) come early in the bag.
        rospy.init_node("test_drive_markers")
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(120))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.arrays = []
        cls.car_at = []  # (t, x, y) of map -> base_link when an array arrives
        sub = rospy.Subscriber("/vsl_viz/markers", MarkerArray, cls._on_markers, queue_size=100)
        bag_path = [a for a in sys.argv[1:] if a.endswith(".bag")][0]
        cls.cycles, cls.ego, cls.lead, cls.vsl, cls.panels, cls.fixes = {}, [], {}, [], {}, []
        cls.fcw_texts = set()
        with rosbag.Bag(bag_path) as bag:
            for topic, msg, _ in bag.read_messages():
                t = msg.header.stamp.to_sec()
                if topic == "/car/radar/tracks":
                    key = tuple((tr.index, round(tr.long_dist_m + 2.25, 2), round(tr.lat_dist_m, 2))
                                for tr in msg.tracks if tr.valid)
                    cls.cycles.setdefault(key, []).append((t, msg))
                elif topic == "/car/state":
                    cls.ego.append((t, msg.speed_mps))
                elif topic == "/car/lead":
                    cls.lead[round(t, 3)] = msg
                elif topic == "/vsl/state":
                    cls.vsl.append(msg)
                elif topic == "/middleway/state":
                    cls.panels.setdefault(panel_text(msg), set()).add(msg.mode)
                    if msg.fcw:
                        cls.fcw_texts.add("BRAKE! TAKE OVER\n" + msg.fcw_reason)
                elif topic == "/gps/fix":
                    cls.fixes.append((t, msg.latitude, msg.longitude))
        cls.end_s = max(t for t, _ in cls.ego)
        with open(os.path.join(GPS2VSL_DATA_DIR, "gantries.csv")) as f:  # the table the node reads
            rows = list(csv.DictReader(f))
        cls.gantry_direction = {int(r["vsl_id"]): r["direction"] for r in rows}
        cls.gantry_position = {int(r["vsl_id"]): (float(r["latitude"]), float(r["longitude"])) for r in rows}

        # Collect until the bag's clock reaches its end (wall-clock bound: the bag plays at 3x).
        wall_end = time.time() + 100.0
        while time.time() < wall_end and rospy.Time.now().to_sec() < cls.end_s - 0.5:
            time.sleep(0.1)
        time.sleep(0.5)
        sub.unregister()

    @classmethod
    def _on_markers(cls, msg):
        cls.arrays.append((rospy.Time.now().to_sec(), msg))
        try:
            tf = cls.tf_buffer.lookup_transform("map", "base_link", rospy.Time(0))
            cls.car_at.append((tf.header.stamp.to_sec(), tf.transform.translation.x, tf.transform.translation.y))
        except tf2_ros.TransformException:
            pass

    def test_arrays_arrive_for_the_whole_bag(self):
        # 10 Hz over the 60 s bag; the first ones wait for a heading (the car must have moved 3 m).
        self.assertGreater(len(self.arrays), 400, "markers at 10 Hz sim time over 60 s")
        for _, a in self.arrays:
            self.assertEqual(a.markers[0].action, Marker.DELETEALL)
            ns = [m.ns for m in a.markers[1:]]
            self.assertEqual(ns.count("ego"), 1)
            self.assertLessEqual(ns.count("panel"), 1)
            for m in a.markers[1:]:
                self.assertEqual(m.action, Marker.ADD)
                self.assertEqual(m.header.frame_id, FRAMES[m.ns], m.ns)
                # On the car: the latest transform, frame-locked; in the map: the fix's stamp.
                if m.header.frame_id == "map":
                    self.assertGreater(m.header.stamp.to_sec(), self.end_s - 60.5)
                else:
                    self.assertEqual(m.header.stamp.to_sec(), 0.0)
                    self.assertTrue(m.frame_locked)

    def test_tracks_follow_a_radar_cycle(self):
        matched = lead_ok = labels_ok = 0
        for _, a in self.arrays:
            boxes = sorted((m for m in a.markers if m.ns == "tracks"), key=lambda m: m.id)
            labels = {m.id: m for m in a.markers if m.ns == "track_labels"}
            key = tuple((m.id, round(m.pose.position.x, 2), round(m.pose.position.y, 2)) for m in boxes)
            self.assertIn(key, self.cycles, "track boxes that match no radar cycle of the bag")
            self.assertEqual(sorted(labels), [m.id for m in boxes])  # a label per box, same count
            t, cycle = self.cycles[key][0]
            matched += 1
            tracks = {tr.index: tr for tr in cycle.tracks if tr.valid}
            self.assertEqual(len(boxes), len(tracks))
            self.assertLess(len(tracks), 16)  # invalid tracks are not drawn
            lead = self.lead.get(round(t, 3))
            lead_index = None
            if lead is not None and lead.valid:
                near = [(math.hypot(tr.long_dist_m - lead.distance_m, tr.lat_dist_m), i) for i, tr in tracks.items()
                        if abs(tr.long_dist_m - lead.distance_m) <= 4.0 and abs(tr.lat_dist_m) <= 2.5]
                lead_index = min(near)[1] if near else None
            colours_ok = True
            for m in boxes:
                tr = tracks[m.id]
                expected = LEAD if m.id == lead_index else (FASTER if tr.rel_speed_mps > 0 else SLOWER)
                if m.id == lead_index or rgba(m) == LEAD:
                    colours_ok &= rgba(m) == expected
                else:
                    self.assertEqual(rgba(m), expected, f"track {m.id} rel {tr.rel_speed_mps}")
                speeds = {f"{(v + tr.rel_speed_mps) * MPH:.0f} mph" for tt, v in self.ego if abs(tt - t) <= 0.11}
                labels_ok += labels[m.id].text in speeds
                self.assertAlmostEqual(m.pose.position.x, tr.long_dist_m + 2.25, places=3)
            lead_ok += colours_ok
        self.assertGreater(matched, 400)
        # The lead message and the radar cycle of one stamp may reach the node in different timer
        # periods: allow a few arrays where the highlight is one cycle late.
        self.assertGreaterEqual(lead_ok, 0.97 * matched)
        n_labels = sum(len([m for m in a.markers if m.ns == "track_labels"]) for _, a in self.arrays)
        self.assertGreaterEqual(labels_ok, 0.97 * n_labels)
        # The scene has both faster (left lane) and slower (right lane) vehicles and a lead.
        colours = {rgba(m) for _, a in self.arrays for m in a.markers if m.ns == "tracks"}
        self.assertEqual(colours, {FASTER, SLOWER, LEAD})

    def test_panel_shows_the_controller_state(self):
        seen_modes = set()
        for _, a in self.arrays:
            for m in (m for m in a.markers if m.ns == "panel"):
                self.assertIn(m.text, self.panels, "panel text that matches no /middleway/state")
                mode = MODE_NAMES.index(m.text.split("\n")[0].split(" ")[0])
                self.assertIn(mode, self.panels[m.text])
                seen_modes.add(mode)
        self.assertEqual(seen_modes, {0, 1, 2, 3, 4})

    def test_forward_collision_warning_is_shown_while_the_bag_warns(self):
        """The bag warns for 0.55 s at the cut-in (40 s): the red text and wall appear with a
        reason the bag gave, and in no array outside the warning."""
        self.assertTrue(self.fcw_texts, "the scene bag has a forward-collision warning")
        shown = 0
        for _, a in self.arrays:
            fcw = [m for m in a.markers if m.ns == "fcw"]
            panel = [m for m in a.markers if m.ns == "panel"]
            if not fcw:
                continue
            shown += 1
            self.assertEqual(len(fcw), 2)  # the text and the wall
            text = [m for m in fcw if m.type == Marker.TEXT_VIEW_FACING][0]
            self.assertIn(text.text, self.fcw_texts)
            self.assertEqual(rgba(text), (1.0, 0.0, 0.0, 1.0))
            self.assertTrue(panel and panel[0].text.startswith("CBF"))  # the barrier binds then
        self.assertGreaterEqual(shown, 2)  # 0.55 s at 10 Hz, whatever the timer's phase

    def test_gantries_show_their_posted_limits(self):
        active_seen = set()
        limits = {(s.gantry_id, f"{s.posted_limit_mph:.0f} mph") for s in self.vsl if s.valid}
        for _, a in self.arrays:
            for m in (m for m in a.markers if m.ns == "gantry_labels"):
                self.assertEqual(self.gantry_direction[m.id], "e", "a westbound gantry on an eastbound drive")
                lines = m.text.split("\n")
                self.assertEqual(lines[0], f"gantry {m.id}")
                if rgba(m) == ACTIVE_GANTRY:
                    self.assertIn((m.id, lines[1]), limits)
                    active_seen.add((m.id, lines[1]))
                else:
                    self.assertEqual(rgba(m), OTHER_GANTRY)
                    # A gantry passed shows the limit seen last, others an unknown limit.
                    self.assertTrue(lines[1] == "? mph" or lines[1].endswith(" s ago)"), lines[1])
        self.assertEqual(active_seen, {(21, "55 mph"), (22, "50 mph")})

    def test_map_frame_puts_the_car_through_the_gantries(self):
        # The car drives along the mile-marker line through gantry 21 (MM 63.76): the closest
        # map -> base_link comes within a few metres of the gantry marker.
        g21 = [m.pose.position for _, a in self.arrays for m in a.markers if m.ns == "gantries" and m.id == 21]
        self.assertTrue(g21)
        self.assertTrue(self.car_at)
        closest = min(math.hypot(x - g21[0].x, y - g21[0].y) for _, x, y in self.car_at)
        self.assertLess(closest, 15.0)  # ~2.5 m travelled per 0.1 s array at 25 m/s, plus rounding
        # The marker sits at the table's latitude/longitude in the ENU frame anchored at MM 62.00
        # (36.0205850, -86.6274000): an equirectangular check (error << 0.1 % over 3 km).
        lat, lon = self.gantry_position[21]
        r_m = 6371008.8
        east = math.radians(lon + 86.6274000) * r_m * math.cos(math.radians((lat + 36.0205850) / 2))
        north = math.radians(lat - 36.0205850) * r_m
        self.assertAlmostEqual(g21[0].x, east, delta=0.005 * abs(east))
        self.assertAlmostEqual(g21[0].y, north, delta=0.005 * abs(north))
        self.assertGreater(east, 1000.0)  # east-southeast of the origin
        self.assertLess(north, -1000.0)

    def test_tf_heading_and_radar_mount(self):
        radar = self.tf_buffer.lookup_transform("base_link", "radar", rospy.Time(0))
        self.assertAlmostEqual(radar.transform.translation.x, 3.6)
        self.assertAlmostEqual(radar.transform.translation.z, 0.5)
        # Heading: the bearing between the fixes around the newest transform (flat earth is
        # plenty over 10 m), yaw counter-clockwise from east.
        tf = self.tf_buffer.lookup_transform("map", "base_link", rospy.Time(0))
        t = tf.header.stamp.to_sec()
        q = tf.transform.rotation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        before = [f for f in self.fixes if t - 1.0 <= f[0] <= t]
        (_, la0, lo0), (_, la1, lo1) = before[0], before[-1]
        expected = math.atan2(la1 - la0, (lo1 - lo0) * math.cos(math.radians(la0)))
        self.assertLess(abs(math.remainder(yaw - expected, 2 * math.pi)), math.radians(5))
        self.assertLess(expected, 0.0)  # eastbound here runs east-southeast


if __name__ == "__main__":
    rostest.rosrun(PKG, "drive_markers_from_bag", DriveMarkersFromBag, sys.argv)
