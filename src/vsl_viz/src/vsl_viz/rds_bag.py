"""The trajectory (time, mile marker) of a drive bag for the RDS latency analysis.

Topics, in order of preference:
- ``/vsl/state`` (gps2vsl/VslState): ``vehicle_mile_marker`` at ``header.stamp``; points with
  a NaN mile marker, outside the corridor or with ``direction == DIRECTION_EAST`` are dropped;
- ``/gps/fix`` (sensor_msgs/NavSatFix): latitude/longitude projected on the I-24 mile-marker
  line (mm_locations.csv); fixes with ``status.status < 0`` (no fix), farther than
  ``MAX_OFF_LINE_M`` from the line, or moving eastbound (mile marker rising) are dropped.
Messages are read with the definitions stored in the bag, so the bag's message packages need
not be built. A zero header stamp falls back to the bag's record time. The trajectory is
thinned to one point per second, as the virtual probes are sampled.
"""

import csv
import math

import numpy as np

from .rds import RdsInputError

VSL_STATE_TYPE = "gps2vsl/VslState"
NAV_SAT_FIX_TYPE = "sensor_msgs/NavSatFix"
DIRECTION_EAST = 1
MAX_OFF_LINE_M = 100.0
EARTH_RADIUS_M = 6371000.0
# Eastbound when the mile marker rises by more than this over 2 s (about 3.6 mph).
EASTBOUND_MM_PER_2S = 0.002


def load_mm_line(path):
    """mm_locations.csv -> (mm, lat, lon) arrays sorted by mile marker."""
    try:
        with open(path, newline="") as fh:
            rows = [(float(r["mm"]), float(r["latitude"]), float(r["longitude"]))
                    for r in csv.DictReader(fh)]
    except (OSError, KeyError, ValueError) as e:
        raise RdsInputError("cannot read the mile-marker line %s: %s" % (path, e))
    if len(rows) < 2:
        raise RdsInputError("%s: the mile-marker line needs at least 2 points" % path)
    a = np.array(sorted(rows))
    return a[:, 0], a[:, 1], a[:, 2]


def project_to_mm(lat_deg, lon_deg, mm_line):
    """Mile marker of each (lat, lon) on the polyline, and its distance to it (m)."""
    mm, la, lo = mm_line
    lat0 = math.radians(float(np.mean(la)))

    def xy(lat, lon):  # local equirectangular metres: ample for a 20 mile corridor
        return (np.radians(lon) * math.cos(lat0) * EARTH_RADIUS_M,
                np.radians(lat) * EARTH_RADIUS_M)

    lx, ly = xy(la, lo)
    px, py = xy(np.asarray(lat_deg, float), np.asarray(lon_deg, float))
    ax, ay = lx[:-1], ly[:-1]
    dx, dy = lx[1:] - ax, ly[1:] - ay
    seg2 = dx * dx + dy * dy
    out_mm = np.full(px.shape, np.nan)
    out_d = np.full(px.shape, np.inf)
    for s in range(0, px.size, 2000):  # chunks bound the memory of points x segments
        qx, qy = px[s:s + 2000, None], py[s:s + 2000, None]
        u = np.clip(((qx - ax) * dx + (qy - ay) * dy) / seg2, 0.0, 1.0)
        ex, ey = ax + u * dx - qx, ay + u * dy - qy
        d2 = ex * ex + ey * ey
        k = np.argmin(d2, axis=1)
        r = np.arange(k.size)
        out_mm[s:s + 2000] = mm[k] + u[r, k] * (mm[k + 1] - mm[k])
        out_d[s:s + 2000] = np.sqrt(d2[r, k])
    return out_mm, out_d


def _stamp(msg, bag_time):
    st = msg.header.stamp
    t = st.secs + st.nsecs * 1e-9
    return (t, False) if t > 0 else (bag_time.to_sec(), True)


def one_per_second(t, *arrays):
    """Keeps the first point of every whole second (time-sorted)."""
    order = np.argsort(t, kind="stable")
    t = t[order]
    _, keep = np.unique(np.floor(t), return_index=True)
    return (t[keep],) + tuple(a[order][keep] for a in arrays)


def read_trajectory(bag_path, vsl_topic="/vsl/state", gps_topic="/gps/fix", mm_line=None,
                    progress=None):
    """Returns (t_s, x_mm, info) of the westbound points of a drive bag."""
    try:
        import rosbag
    except ImportError as e:
        raise RdsInputError("--bag needs the ROS Python module rosbag (Debian python3-rosbag) "
                            "under /usr/bin/python3: %s" % e)
    try:
        bag = rosbag.Bag(bag_path)
    except Exception as e:  # rosbag raises ROSBagException, OSError, ...
        raise RdsInputError("cannot open bag %s: %s" % (bag_path, e))
    with bag:
        topics = bag.get_type_and_topic_info().topics
        listing = ", ".join("%s (%s)" % (k, v.msg_type) for k, v in sorted(topics.items()))
        if vsl_topic in topics and topics[vsl_topic].msg_type == VSL_STATE_TYPE:
            topic, kind = vsl_topic, "vsl_state"
        elif gps_topic in topics and topics[gps_topic].msg_type == NAV_SAT_FIX_TYPE:
            topic, kind = gps_topic, "gps_fix"
        else:
            raise RdsInputError(
                "bag %s has neither %s (%s) nor %s (%s); its topics: %s"
                % (bag_path, vsl_topic, VSL_STATE_TYPE, gps_topic, NAV_SAT_FIX_TYPE,
                   listing or "none"))
        if kind == "gps_fix" and mm_line is None:
            raise RdsInputError("reading %s needs the mile-marker line (--mm-locations)" % topic)
        total = topics[topic].message_count
        t, a, b, c = [], [], [], []
        dropped = {}
        bag_time_used = 0

        def drop(reason):
            dropped[reason] = dropped.get(reason, 0) + 1

        n = 0
        try:
            for n, (_, msg, bag_time) in enumerate(bag.read_messages(topics=[topic]), start=1):
                if progress and (n % 5000 == 0 or n == total):
                    progress("reading %s: %d/%d messages" % (topic, n, total))
                ts, fell_back = _stamp(msg, bag_time)
                bag_time_used += fell_back
                if kind == "vsl_state":
                    x = msg.vehicle_mile_marker
                    if not math.isfinite(x):
                        drop("no_mile_marker")
                    elif not msg.in_corridor:
                        drop("outside_corridor")
                    elif msg.direction == DIRECTION_EAST:
                        drop("eastbound")
                    else:
                        t.append(ts)
                        a.append(x)
                else:
                    if msg.status.status < 0:
                        drop("no_fix")
                    elif not (math.isfinite(msg.latitude) and math.isfinite(msg.longitude)):
                        drop("no_fix")
                    else:
                        t.append(ts)
                        b.append(msg.latitude)
                        c.append(msg.longitude)
        except Exception as e:  # rosbag raises ROSBagException, OSError (bz2/lz4), struct.error...
            raise RdsInputError("bag %s is damaged: reading %s failed after %d of %d messages "
                                "(%s: %s)" % (bag_path, topic, n, total, type(e).__name__, e))
    t = np.array(t, dtype=float)
    if kind == "vsl_state":
        x = np.array(a, dtype=float)
        t, x = one_per_second(t, x) if t.size else (t, x)
    else:
        t, lat, lon = one_per_second(t, np.array(b), np.array(c)) if t.size else (t, t, t)
        x, dist = project_to_mm(lat, lon, mm_line) if t.size else (t, t)
        on_line = dist <= MAX_OFF_LINE_M
        dropped["off_the_i24_line"] = int((~on_line).sum())
        t, x = t[on_line], x[on_line]
        if t.size >= 3:
            dmm = np.empty_like(x)
            dmm[1:-1] = (x[2:] - x[:-2]) * 2.0 / np.maximum(t[2:] - t[:-2], 1e-6)
            dmm[0], dmm[-1] = dmm[1], dmm[-2]
            west = dmm <= EASTBOUND_MM_PER_2S
            dropped["eastbound"] = int((~west).sum())
            t, x = t[west], x[west]
    info = {"bag": str(bag_path), "topic": topic, "type": topics[topic].msg_type,
            "messages": int(total), "points_1hz": int(t.size), "dropped": dropped,
            "stamps_from_bag_time": int(bag_time_used)}
    return t, x, info
