"""The refusal tests' harness, one for every package: a node started with a bad value of one
numeric parameter must refuse to start (exit status 1, the parameter named in its output).

    from middleway_common.refusal import bad_values, private_master, Starter
    with private_master() as env:
        starter = Starter(binary, env)
        assert starter.keeps_running("control", base)        # the check can tell the two apart
        failures = starter.refusals([(param, value) for ...], base)

Each case runs in its own private namespace (/refusal/<name>), so cases can run in parallel;
/use_sim_time and other global parameters are the caller's.
"""
import concurrent.futures
import contextlib
import os
import subprocess
import threading
import time

from middleway_common.ports import free_port

NAN, INF = float("nan"), float("inf")


def bad_values(negative, out_of_range):
    """NaN, +Inf, -Inf, then the parameter's own negative and out-of-range values (an int
    parameter gets the non-finite ones as floats: a wrong type, refused as such)."""
    return [NAN, INF, -INF, negative, out_of_range]


def cases(table):
    """(param, value) for every parameter of {param: (negative, out_of_range)}."""
    return [(param, v) for param, (neg, oor) in table.items() for v in bad_values(neg, oor)]


@contextlib.contextmanager
def private_master():
    """A rosmaster of its own on a free port; yields the environment that reaches it (also
    set in os.environ, for rospy in this process)."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOSTNAME="127.0.0.1")
    env.pop("ROS_IP", None)
    os.environ.update(env)
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        import rosgraph
        deadline = time.time() + 30
        while not rosgraph.Master("/refusal").is_online():
            if time.time() > deadline:
                raise RuntimeError("rosmaster did not come up")
            time.sleep(0.2)
        yield env
    finally:
        master.terminate()
        master.wait(timeout=20)


class Starter:
    NS = "/refusal"

    def __init__(self, binary, env, timeout_s=30.0):
        import rosgraph
        self.binary, self.env, self.timeout_s = binary, env, timeout_s
        self.params = rosgraph.Master("/refusal_starter")
        self.lock = threading.Lock()  # one XML-RPC connection: not for two threads at once

    def start(self, name, params):
        with self.lock:
            for k, v in params.items():
                key = k if k.startswith("/") else f"{self.NS}/{name}/{k}"  # "/x/y": a global one
                self.params.setParam(key, v)
        return subprocess.Popen([self.binary, f"__name:={name}", f"__ns:={self.NS}"], env=self.env,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def keeps_running(self, name, params, seconds=4.0):
        """(True, output) when the node with these parameters is still running after `seconds`."""
        p = self.start(name, params)
        time.sleep(seconds)
        running = p.poll() is None
        p.terminate()
        try:
            out = p.communicate(timeout=20)[0]
        except subprocess.TimeoutExpired:
            p.kill()
            out = p.communicate()[0]
        return running, out

    def refuses(self, name, params, names):
        """None when the start is refused (exit 1, each of `names` followed by ' in the output),
        else what went wrong."""
        p = self.start(name, params)
        try:
            out = p.communicate(timeout=self.timeout_s)[0]
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            return f"still running after {self.timeout_s:g} s (did not refuse)"
        if p.returncode != 1:
            return f"exit {p.returncode}, want 1: {out.strip()[-300:]}"
        missing = [n for n in names if f"{n}'" not in out]
        if missing:
            return f"the output does not name {missing}: {out.strip()[-300:]}"
        return None

    def refusals(self, bad, base, prefix="case", workers=3):
        """Every (param, value) of `bad` on top of `base`; returns the failures as lines.
        A param may be (param, value, {extra params}, named) for a value set elsewhere."""
        def one(job):
            k, item = job
            param, value = item[0], item[1]
            extra = item[2] if len(item) > 2 else {param: value}
            named = item[3] if len(item) > 3 else param
            params = dict(base)
            params.update(extra)
            why = self.refuses(f"{prefix}_{k}", params, [named])
            return None if why is None else f"{param}={value!r}: {why}"
        with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
            return [r for r in pool.map(one, enumerate(bad)) if r]


def check_node(node, label, bad, base=None, prefix="case"):
    """The whole refusal test of one node, as its main(): a control start with `base` must keep
    running (so a refusal means something), then every case of `bad` must be refused.
    Prints every failure and a summary line; returns the exit status (0 ok, 1 failed)."""
    import sys
    base = dict(base or {})
    with private_master() as env:
        starter = Starter(node, env)
        running, out = starter.keeps_running("control", base)
        if not running:
            print(f"FAIL control: {label} exited with good parameters {base}: {out[-500:]}", file=sys.stderr)
            return 1
        failures = starter.refusals(bad, base, prefix=prefix)
    for f in failures:
        print("FAIL " + f, file=sys.stderr)
    print(f"{len(bad)} bad starts of {label} checked, {len(bad) - len(failures)} refused; "
          f"a control start with good parameters kept running")
    return 1 if failures else 0
