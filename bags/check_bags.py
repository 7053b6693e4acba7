#!/usr/bin/env python3
"""Checks that every bag in bags/ still matches the workspace's message definitions.

A bag written before a message gained a field carries the old md5sum; subscribers then drop
the connection and a rostest replaying it fails far from the cause. This names the bag, the
topic and the command in bags/README.md that regenerates it.

    check_bags.py [BAG_DIR]      (with the workspace's devel/setup.bash sourced)
"""
import glob
import importlib
import os
import sys

import rosbag


def main():
    bag_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    bags = sorted(glob.glob(os.path.join(bag_dir, "*.bag")))
    if not bags:
        print(f"check_bags: no bags in {bag_dir}", file=sys.stderr)
        return 1
    stale = 0
    for path in bags:
        with rosbag.Bag(path) as bag:
            info = bag.get_type_and_topic_info()
        for topic, t in sorted(info.topics.items()):
            pkg, name = t.msg_type.split("/")
            try:
                current = getattr(importlib.import_module(pkg + ".msg"), name)._md5sum
            except (ImportError, AttributeError) as e:
                print(f"{os.path.basename(path)}: {topic}: {t.msg_type} is not built here ({e})")
                stale += 1
                continue
            if current != info.msg_types[t.msg_type]:
                print(f"{os.path.basename(path)}: {topic}: {t.msg_type} changed since the bag was written; "
                      f"regenerate it (bags/README.md says how)")
                stale += 1
    print(f"check_bags: {len(bags)} bags, {stale} stale topics")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
