#!/usr/bin/env python3
"""Launch files agree with can_to_ros's one source of defaults (the core config structs).

can_to_ros_print_defaults prints ReceiverConfig's and AccelSenderConfig's defaults. For every
<param>/<rosparam> a launch file gives the receiver or the sender (args resolved to their
defaults), this test fails when
  - the parameter is not one the node knows (a typo would silently fall back to the default), or
  - the value differs from the core default, unless it is one of the deliberate overrides
    listed below with the reason (a launch file restating a default must restate it exactly).
Values the launch file computes ($(eval), if/unless) cannot be checked here and are skipped.

    launch_defaults_test.py --defaults devel/lib/can_to_ros/can_to_ros_print_defaults \
                            --launch launch/vehicle.launch --launch ...
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import yaml

# (launch file name, node, parameter) -> why this launch file deliberately differs.
OVERRIDES = {
    ("vehicle.launch", "can_receiver", "interface"): "the car reads two buses: powertrain,radar",
    ("replay.launch", "can_receiver", "publish_clock"): "a replay runs the stack on the log's time",
    ("sim.launch", "can_receiver", "source"): "the simulator's bus is a topic",
}
NODES = {
    "can_receiver_node": "can_receiver", "can_to_ros/CanReceiverNodelet": "can_receiver",
    "accel_command_sender_node": "accel_command_sender",
    "can_to_ros/AccelCommandSenderNodelet": "accel_command_sender",
}


def node_kind(node):
    if node.get("pkg") == "can_to_ros" and node.get("type") in NODES:
        return NODES[node.get("type")]
    for word in (node.get("args") or "").split():
        if word in NODES:
            return NODES[word]
    return None


def resolve(text, args):
    """$(arg X) substituted by X's default; None when the value is computed or has no default."""
    if "$(" in re.sub(r"\$\(arg [\w]+\)", "", text):
        return None
    missing = []

    def sub(m):
        name = m.group(1)
        if name not in args:
            missing.append(name)
            return ""
        return args[name]
    out = re.sub(r"\$\(arg ([\w]+)\)", sub, text)
    return None if missing else out


def same(value_text, default):
    """The launch text (as roslaunch would type it) equals the JSON default."""
    if isinstance(default, bool):
        return value_text.strip().lower() == str(default).lower()
    if isinstance(default, (int, float)):
        try:
            return math.isclose(float(value_text), float(default), rel_tol=0, abs_tol=1e-12)
        except ValueError:
            return False
    if isinstance(default, list):
        try:
            return yaml.safe_load(value_text) == default
        except yaml.YAMLError:
            return False
    return value_text == default


def check(path, defaults):
    problems, checked = [], 0
    root = ET.parse(path).getroot()
    args = {a.get("name"): a.get("default") for a in root.iter("arg") if a.get("default") is not None}
    for node in root.iter("node"):
        kind = node_kind(node)
        if kind is None:
            continue
        for p in list(node.iter("param")) + list(node.iter("rosparam")):
            name = p.get("name") or p.get("param")
            if name not in defaults[kind]:
                problems.append(f"{path}: {kind} has no parameter '{name}' (a typo?)")
                continue
            if p.get("if") or p.get("unless"):
                continue
            text = p.get("value") if p.tag == "param" else (p.text or "")
            value = resolve(text, args) if text is not None else None
            if value is None:
                continue
            checked += 1
            key = (os.path.basename(path), kind, name)
            if key in OVERRIDES:
                if same(value, defaults[kind][name]):
                    problems.append(f"{path}: {kind} '{name}' is listed as an override "
                                    f"({OVERRIDES[key]}) but equals the default; drop it from the list")
                continue
            if not same(value, defaults[kind][name]):
                problems.append(f"{path}: {kind} '{name}' = {value!r}, but the core default is "
                                f"{defaults[kind][name]!r} (change one of them, or list a deliberate override)")
    return problems, checked


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--defaults", required=True)
    ap.add_argument("--launch", action="append", required=True)
    a = ap.parse_args()
    defaults = json.loads(subprocess.run([a.defaults], check=True, capture_output=True, text=True).stdout)
    problems, checked = [], 0
    for path in a.launch:
        p, n = check(path, defaults)
        problems += p
        checked += n
    for p in problems:
        print("FAIL " + p, file=sys.stderr)
    print(f"{checked} launch parameters of can_to_ros checked in {len(a.launch)} files, "
          f"{len(problems)} problems")
    if checked == 0:
        print("FAIL nothing checked: the launch files changed shape?", file=sys.stderr)
        return 1
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
