#!/usr/bin/env python3
"""Maintainer tool: compose src/can_to_ros/dbc/rav4_tss2*.dbc from the public DBCs.

Run once by hand (not by the build) with the public DBCs fetched by setup
(`.cache/dbc`, see scripts/fetch_public_dbcs.py); the composed files are committed.
It copies the BO_ blocks, comments and value tables of the messages the stack uses, verbatim,
from opendbc 0.3.1 (powertrain: toyota_nodsu_pt_generated.dbc; radar: toyota_tss2_adas.dbc),
adds DSU_CRUISE.REL_SPEED (only strym's RAV4 DBC defines it) and ACC_HUD (0x411, the FCW
chime) from strym 0.4.23's toyota_rav4_2019.dbc, and writes two variants that
differ only in the scales the sources disagree on (see dbc/README.md).
"""
import argparse
import re
import sys

PT = ["WHEEL_SPEEDS", "SPEED", "PCM_CRUISE", "PCM_CRUISE_2", "BRAKE_MODULE", "GAS_PEDAL",
      "ACC_CONTROL", "DSU_CRUISE", "GEAR_PACKET"]
RADAR = [f"TRACK_A_{i}" for i in range(16)] + [f"TRACK_B_{i}" for i in range(16)]
# From strym 0.4.23's toyota_rav4_2019.dbc: ACC_HUD (0x411), whose FCW bit sounds the cluster's
# chime. opendbc 0.3.1 names the same id PCS_HUD with overlapping signals (PCS_TEMP inside
# SET_ME_X10), which a strict DBC load refuses; strym's layout has none.
STRYM = ["ACC_HUD"]


def blocks(text):
    """name -> (id, BO_ block text) for every message of a DBC text."""
    out = {}
    for m in re.finditer(r"^ ?BO_ (\d+) (\w+) ?:[^\n]*\n(?:[ \t]+SG_[^\n]*\n|[ \t]*\n(?=[ \t]+SG_))*",
                         text, re.M):
        out[m.group(2)] = (int(m.group(1)), m.group(0).strip(" ").rstrip() + "\n")
    return out


def extras(text, ids):
    lines = []
    for line in text.splitlines():
        m = re.match(r"^(CM_ SG_|VAL_) (\d+) ", line)
        if m and int(m.group(2)) in ids:
            lines.append(line)
    return lines


def compose(pt_text, radar_text, strym_text, rel_speed_scale, rel_accel_scale, title):
    pt, radar, strym = blocks(pt_text), blocks(radar_text), blocks(strym_text)
    body, ids = [], []
    for name in PT:
        mid, block = pt[name]
        if name == "DSU_CRUISE":
            block = block.rstrip("\n") + \
                f'\n SG_ REL_SPEED : 47|12@0- ({rel_speed_scale},0) [-100|100] "m/s" XXX\n'
        body.append(block)
        ids.append(mid)
    for name in RADAR:
        mid, block = radar[name]
        block = block.replace("REL_SPEED : 47|12@0- (0.025,0)", f"REL_SPEED : 47|12@0- ({rel_speed_scale},0)")
        block = block.replace("REL_ACCEL : 15|7@0- (1,0)", f"REL_ACCEL : 15|7@0- ({rel_accel_scale},0)")
        body.append(block)
        ids.append(mid)
    for name in STRYM:
        mid, block = strym[name]
        body.append(block)
        ids.append(mid)
    n_pt, n_radar = len(PT), len(PT) + len(RADAR)
    notes = (extras(pt_text, set(ids[:n_pt])) + extras(radar_text, set(ids[n_pt:n_radar])) +
             extras(strym_text, set(ids[n_radar:])))
    head = radar_text[:radar_text.index("BU_:")]
    return (f'{head}BU_: XXX DSU HCU\n\n\n' + "\n".join(body) + "\n\n" +
            f'CM_ "{title}";\n' + "\n".join(notes) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cache", default=".cache/dbc")
    ap.add_argument("--out", default="src/can_to_ros/dbc")
    a = ap.parse_args()
    pt = open(f"{a.cache}/toyota_nodsu_pt_generated.dbc").read()
    radar = open(f"{a.cache}/toyota_tss2_adas.dbc").read()
    strym = open(f"{a.cache}/toyota_rav4_2019.dbc").read()
    open(f"{a.out}/rav4_tss2.dbc", "w").write(compose(
        pt, radar, strym, "0.025", "1",
        "middleway RAV4 TSS2 DBC: opendbc 0.3.1 layouts and scales (REL_SPEED 0.025 m/s, REL_ACCEL raw); see README.md"))
    open(f"{a.out}/rav4_tss2_strym_scales.dbc", "w").write(compose(
        pt, radar, strym, "0.01785", "0.14285",
        "middleway RAV4 TSS2 DBC, variant with strym 0.4.23 scales (REL_SPEED 0.01785 m/s, REL_ACCEL x 0.14285); see README.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
