#!/usr/bin/env python3
"""Copy a bag keeping chosen topics, each at most at a given rate (by message stamp), compressed.

    downsample_bag.py IN.bag OUT.bag TOPIC[=HZ] ...     (no =HZ: every message)

Used to make the small bags in bags/ from a full simulator recording (see bags/README.md).
"""
import sys

import rosbag


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    src, dst, specs = sys.argv[1], sys.argv[2], sys.argv[3:]
    rate = {}
    for s in specs:
        topic, _, hz = s.partition("=")
        rate[topic] = float(hz) if hz else 0.0
    last = {}
    kept = {t: 0 for t in rate}
    with rosbag.Bag(src) as bin_, rosbag.Bag(dst, "w", compression=rosbag.Compression.BZ2) as bout:
        for topic, msg, t in bin_.read_messages(topics=list(rate)):
            stamp = msg.header.stamp.to_sec() if hasattr(msg, "header") else t.to_sec()
            hz = rate[topic]
            if hz > 0 and topic in last and stamp - last[topic] < 1.0 / hz - 1e-6:
                continue
            last[topic] = stamp
            kept[topic] += 1
            bout.write(topic, msg, t)
    for topic, n in kept.items():
        print(f"{topic}: {n} messages", file=sys.stderr)


if __name__ == "__main__":
    main()
