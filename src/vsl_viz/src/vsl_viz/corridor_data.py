"""Where the I-24 corridor tables are: gps2vsl's data/ (mm_locations.csv, gantries.csv), the
one copy the workspace ships. In a source tree (rosrun from a devel space, tests, a checkout
without ROS sourced) it lies next to this package; installed, rospkg finds gps2vsl's share."""

import os

_SOURCE_TREE_DATA = os.path.normpath(os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "gps2vsl", "data"))


def gps2vsl_data_path(name):
    """Path of gps2vsl's data/<name> (the source-tree path when neither is found)."""
    cand = os.path.join(_SOURCE_TREE_DATA, name)
    if os.path.exists(cand):
        return cand
    try:  # installed layout: ask ROS where gps2vsl's share folder is
        import rospkg
        return os.path.join(rospkg.RosPack().get_path("gps2vsl"), "data", name)
    except Exception:
        return cand
