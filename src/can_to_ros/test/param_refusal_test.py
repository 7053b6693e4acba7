#!/usr/bin/env python3
"""Every numeric parameter of both can_to_ros nodelets refuses a bad value at start.

Starts each nodelet standalone (can_receiver_node, accel_command_sender_node) against a private
rosmaster, once per (parameter, bad value): NaN, +Inf, -Inf, a negative value and an out-of-range
one. Each start must fail: exit status 1 and the parameter named (middleway_common.refusal,
the harness of every package's refusal test). The sender runs with
the topic sink, which is observable: a subscriber on its car/can/tx counts every frame any of
those starts sent, and the count must stay 0. A control start with good parameters first
checks that the observer does see the sender's frames (so "no frame" means something).

    param_refusal_test.py --receiver devel/lib/can_to_ros/can_receiver_node \
                          --sender devel/lib/can_to_ros/accel_command_sender_node
"""
import argparse
import sys
import threading
import time

from middleway_common.refusal import bad_values, private_master, Starter

# parameter -> (negative value, out-of-range value); each is outside the documented range
# (README_vehicle_io.md, AccelSenderConfig / ReceiverConfig::validate). NaN, +Inf and -Inf are
# added for every one. Integer parameters get the non-finite values as floats: a wrong type.
SENDER = {
    "min_accel_mps2": (-3.6, 0.5),        # [-3.5, 0]
    "max_accel_mps2": (-0.1, 2.1),        # [0, 2.0]
    "max_command_age_s": (-0.1, 1.5),     # (0, 1]
    "max_cruise_age_s": (-0.1, 1.5),      # (0, 1]
    "engage_hold_s": (-0.5, 6.0),         # [0.5, 5]
    "rate_hz": (-30.0, 1000.0),           # [10, 100]
    "bus": (-1, 16),                      # whole number [0, 15]
    "reconnect_max_s": (-0.5, 11.0),      # (0, 10]
    "fcw_repeat_s": (-1.0, 10.0),         # [0.1, 5]
    "allowed_ids": ([835, -1], [835, 2048]),  # 11-bit ids [0, 0x7FF]
    "accel_cmd_min_rate_hz": (-40.0, 2000.0),  # (0, 1000], <= accel_cmd_max_rate_hz
    "accel_cmd_max_rate_hz": (-60.0, 2000.0),  # (0, 1000]
    "accel_cmd_max_stamp_age_s": (-0.2, 61.0),  # (0, 60]
    "cruise_min_rate_hz": (-25.0, 2000.0),
    "cruise_max_rate_hz": (-40.0, 2000.0),
    "cruise_max_stamp_age_s": (-0.5, 61.0),
}
RECEIVER = {
    "rate": (-1.0, 1e4),                  # [0, 1000]
    "clock_period_s": (-0.005, 2.0),      # (0, 1]
    "start_delay_s": (-1.0, 100.0),       # [0, 60]
    "rx_timeout_s": (-1.0, 61.0),         # (0, 60]
    "powertrain_bus": (-2, 16),           # whole number [-1, 15]
    "radar_bus": (-2, 16),                # whole number [-1, 15]
}
# The rest of each configuration is good: only the parameter under test is wrong.
SENDER_BASE = {"sink": "topic"}
RECEIVER_BASE = {"source": "topic"}


def cases(table):
    for param, (negative, out_of_range) in table.items():
        for i, value in enumerate(bad_values(negative, out_of_range)):
            if isinstance(negative, list) and i < 3:
                value = [835, value]  # a non-finite entry in the list
            yield param, value


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--receiver", required=True)
    ap.add_argument("--sender", required=True)
    a = ap.parse_args()
    with private_master() as env:
        return run(a, env)


def run(a, env):
    import rospy
    from can_to_ros.msg import CanFrame

    rospy.init_node("param_refusal_test", disable_signals=True)
    frames = []
    lock = threading.Lock()

    def on_frame(msg):
        with lock:
            frames.append(msg.id)

    rospy.Subscriber(Starter.NS + "/car/can/tx", CanFrame, on_frame, queue_size=1000)
    sender, receiver = Starter(a.sender, env), Starter(a.receiver, env)

    # Control: a good sender does send, and the observer sees it.
    control = sender.start("sender_control", dict(SENDER_BASE))
    deadline = time.time() + 20
    while time.time() < deadline:
        with lock:
            if len(frames) >= 10:
                break
        time.sleep(0.1)
    control.terminate()
    control.communicate(timeout=20)
    with lock:
        seen = len(frames)
    if seen < 10:
        print(f"FAIL control: a good sender sent {seen} frames on {Starter.NS}/car/can/tx in 20 s; "
              "the observer cannot tell", file=sys.stderr)
        return 1
    time.sleep(1.0)  # let the control's last frames arrive before counting from zero
    with lock:
        frames.clear()

    sender_cases, receiver_cases = list(cases(SENDER)), list(cases(RECEIVER))
    failures = ["sender " + f for f in sender.refusals(sender_cases, SENDER_BASE, prefix="sender")]
    failures += ["receiver " + f for f in receiver.refusals(receiver_cases, RECEIVER_BASE, prefix="receiver")]
    time.sleep(1.0)
    with lock:
        sent = list(frames)
    if sent:
        failures.append(f"the refused senders sent {len(sent)} frames (ids {sorted(set(sent))})")
    for f in failures:
        print("FAIL " + f, file=sys.stderr)
    n = len(sender_cases) + len(receiver_cases)
    print(f"{n} refused starts checked ({n - len(failures)} ok), "
          f"control sender frames seen: {seen}, frames from refused senders: {len(sent)}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
