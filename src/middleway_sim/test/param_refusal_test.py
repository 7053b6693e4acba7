#!/usr/bin/env python3
"""sim_node (middleway_sim/SimNodelet standalone) refuses every bad value of each numeric
parameter: NaN, +Inf, -Inf, a negative and an out-of-range one; exit 1 naming the parameter
(middleway_common.refusal), before it loads a file or publishes anything. The tick rates it
reads from the stack's nodes (the sender's rate_hz, gps2vsl's publish_rate_hz, named
sender_rate_hz and vsl_rate_hz in its message) too. A control start keeps running (it waits
for the stack).

    param_refusal_test.py --node devel/lib/middleway_sim/sim_node
"""
import argparse
import sys

from middleway_common.refusal import bad_values, cases, check_node

# parameter -> (negative, out-of-range): the README's parameter table (sim_node_config.cpp's
# validate). Integers (seed, ego_lane) get the non-finite values as floats: a wrong type. seed's
# range is every non-negative 32-bit integer, so its out-of-range value is 2^31 (a double here:
# a parameter server int cannot hold it).
TABLE = {
    "duration_s": (-1.0, 86401.0),             # [0, 86400]
    "time_factor": (-1.0, 1001.0),             # [0, 1000]
    "truth_rate_hz": (-20.0, 101.0),           # (0, 100]
    "progress_period_s": (-30.0, 86401.0),     # (0, 86400]
    "wait_for_stack_s": (-1.0, 3601.0),        # (0, 3600]
    "step_timeout_s": (-1.0, 601.0),           # (0, 600]
    "seed": (-1, 2147483648.0),                # whole number [0, 2^31 - 1]
    "start_mm": (-1.0, 81.5),                  # [53, 80.99] (the mapped corridor)
    "end_mm": (-1.0, 81.5),                    # [53, 80.99]
    "ego_lane": (-1, 5),                       # whole number [1, 4]
    "initial_speed_mps": (-1.0, 46.0),         # [0, 45]
    "start_offset_s": (-1.0, 86401.0),         # [0, 86400]
    "gps_noise_m": (-1.0, 101.0),              # [0, 100]
    "leader_gap_m": (-1.0, 1001.0),            # (0, 1000]
    "radar_dropout_probability": (-0.1, 1.1),  # [0, 1]
    "radar_long_noise_m": (-1.0, 11.0),        # [0, 10]
    "radar_speed_noise_mps": (-1.0, 11.0),     # [0, 10]
}
# Read from the stack's own nodes (~sender_node, ~vsl_node): (their parameter, the sim's name,
# negative, out-of-range); each (0, 1000].
OTHER_NODES = [("sender_node", "rate_hz", "sender_rate_hz", -30.0, 1001.0),
               ("vsl_node", "publish_rate_hz", "vsl_rate_hz", -10.0, 1001.0)]
# The rest is good: no traffic (it would need RDS data), nothing to wait for but the stack.
BASE = {"traffic": False}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True)
    a = ap.parse_args()
    bad = cases(TABLE)
    for node_param, param, name, negative, out_of_range in OTHER_NODES:
        for k, value in enumerate(bad_values(negative, out_of_range)):
            other = f"/refusal_{name}_{k}"
            bad.append((name, value, {node_param: other, f"{other}/{param}": value}, name))
    return check_node(a.node, "sim_node", bad, BASE, prefix="sim")


if __name__ == "__main__":
    sys.exit(main())
