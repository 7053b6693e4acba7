#!/usr/bin/env python3
"""Every numeric parameter of both can_to_ros nodelets refuses a bad value at start.

Starts each nodelet standalone (can_receiver_node, accel_command_sender_node) against a private
roscore, once per (parameter, bad value): NaN, +Inf, -Inf, a negative value and an out-of-range
one. Each start must fail: exit status 1 and the parameter named on stderr. The sender runs with
the topic sink, which is observable: a subscriber on its car/can/tx counts every frame any of
those starts sent, and the count must stay 0. A control start with good parameters first
checks that the observer does see the sender's frames (so "no frame" means something).

    param_refusal_test.py --receiver devel/lib/can_to_ros/can_receiver_node \
                          --sender devel/lib/can_to_ros/accel_command_sender_node
"""
import argparse
import concurrent.futures
import os
import socket
import subprocess
import sys
import threading
import time

NAN, INF = float("nan"), float("inf")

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
NS = "/probe"


def cases(table):
    for param, (negative, out_of_range) in table.items():
        bad = [NAN, INF, -INF, negative, out_of_range]
        for i, value in enumerate(bad):
            if isinstance(negative, list) and i < 3:
                value = [835, value]  # a non-finite entry in the list
            yield param, value


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--receiver", required=True)
    ap.add_argument("--sender", required=True)
    a = ap.parse_args()

    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOSTNAME="127.0.0.1")
    env.pop("ROS_IP", None)
    os.environ.update(env)
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        return run(a, env)
    finally:
        core.terminate()
        core.wait(timeout=20)


def run(a, env):
    import rosgraph
    import rospy
    from can_to_ros.msg import CanFrame

    master = rosgraph.Master("/param_refusal_test")
    deadline = time.time() + 30
    while not master.is_online():
        if time.time() > deadline:
            print("roscore did not come up", file=sys.stderr)
            return 1
        time.sleep(0.2)
    rospy.init_node("param_refusal_test", disable_signals=True)
    frames = []
    lock = threading.Lock()

    def on_frame(msg):
        with lock:
            frames.append(msg.id)

    rospy.Subscriber(NS + "/car/can/tx", CanFrame, on_frame, queue_size=1000)

    def start(binary, name, params, timeout_s=30):
        for k, v in params.items():
            rospy.set_param(f"{NS}/{name}/{k}", v)
        p = subprocess.Popen([binary, f"__name:={name}", f"__ns:={NS}"], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        return p

    # Control: a good sender does send, and the observer sees it.
    control = start(a.sender, "sender_control", dict(SENDER_BASE))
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
        print(f"FAIL control: a good sender sent {seen} frames on {NS}/car/can/tx in 20 s; "
              "the observer cannot tell", file=sys.stderr)
        return 1
    time.sleep(1.0)  # let the control's last frames arrive before counting from zero
    with lock:
        frames.clear()

    failures = []

    def one(job):
        kind, binary, base, k, param, value = job
        name = f"{kind}_{param}_{k}"
        params = dict(base)
        params[param] = value
        p = start(binary, name, params)
        try:
            out, err = p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            out, err = p.communicate()
            return f"{kind} {param}={value!r}: still running after 30 s (did not refuse)"
        if p.returncode != 1:
            return f"{kind} {param}={value!r}: exit {p.returncode}, want 1; stderr: {err.strip()[-300:]}"
        if f"{param}'" not in err:
            return f"{kind} {param}={value!r}: stderr does not name the parameter: {err.strip()[-300:]}"
        return None

    jobs = []
    for kind, binary, base, table in (("sender", a.sender, SENDER_BASE, SENDER),
                                      ("receiver", a.receiver, RECEIVER_BASE, RECEIVER)):
        for k, (param, value) in enumerate(cases(table)):
            jobs.append((kind, binary, base, k, param, value))
    with concurrent.futures.ThreadPoolExecutor(max_workers=3) as pool:
        for result in pool.map(one, jobs):
            if result:
                failures.append(result)
    time.sleep(1.0)
    with lock:
        sent = list(frames)
    if sent:
        failures.append(f"the refused senders sent {len(sent)} frames (ids {sorted(set(sent))})")
    for f in failures:
        print("FAIL " + f, file=sys.stderr)
    print(f"{len(jobs)} refused starts checked ({len(jobs) - len(failures)} ok), "
          f"control sender frames seen: {seen}, frames from refused senders: {len(sent)}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
