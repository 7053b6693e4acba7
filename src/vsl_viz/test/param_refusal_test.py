#!/usr/bin/env python3
"""drive_markers_node (vsl_viz/DriveMarkersNodelet standalone) refuses every bad value of each
numeric parameter: NaN, +Inf, -Inf, a negative and an out-of-range one; exit 1 naming the
parameter (middleway_common.refusal). A control start with the defaults keeps running.

    param_refusal_test.py --node devel/lib/vsl_viz/drive_markers_node
"""
import argparse
import sys

from middleway_common.refusal import cases, check_node

# parameter -> (negative, out-of-range): the ranges of the README's parameter table
# (DriveMarkersConfig::validate); where a negative value is allowed, one below the range.
TABLE = {
    "origin_latitude_deg": (-90.5, 90.5),      # [-90, 90]
    "origin_longitude_deg": (-180.5, 180.5),   # [-180, 180]
    "radar_x_m": (-10.5, 10.5),                # [-10, 10]
    "radar_y_m": (-5.5, 5.5),                  # [-5, 5]
    "radar_z_m": (-5.5, 5.5),                  # [-5, 5]
    "rate_hz": (-10.0, 101.0),                 # (0, 100]
    "gantry_radius_m": (-1.0, 20001.0),        # (0, 20000]
    "road_radius_m": (-1.0, 20001.0),          # (0, 20000]
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True)
    a = ap.parse_args()
    return check_node(a.node, "drive_markers_node", cases(TABLE), prefix="drive_markers")


if __name__ == "__main__":
    sys.exit(main())
