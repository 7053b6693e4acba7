"""The standalone node made by middleway_add_nodelet_node: it exits 1 naming the parameter when a
value is bad (NaN, infinite, out of range, wrong type), warns about an unknown parameter, and
starts (exit 0) with good values. Runs its own rosmaster on a free port."""
import os
import subprocess
import time

import pytest

from middleway_common.ports import free_port

NODE = os.environ["MW_PARAM_PROBE_NODE"]


@pytest.fixture(scope="module")
def master():
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
    proc = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 20
    while time.time() < deadline:
        if subprocess.run(["rosparam", "list"], env=env, capture_output=True).returncode == 0:
            break
        time.sleep(0.2)
    yield env
    proc.terminate()
    proc.wait(timeout=10)


def run(env, **params):
    # private parameters set as a launch file would, as YAML (.nan, .inf)
    subprocess.run(["rosparam", "delete", "/probe"], env=env, capture_output=True)
    if params:
        text = "".join(f"{name}: {value}\n" for name, value in params.items())
        subprocess.run(["rosparam", "load", "-", "/probe"], env=env, input=text, text=True,
                       check=True)
    return subprocess.run([NODE, "__name:=probe"], env=env, capture_output=True, text=True,
                          timeout=30)


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "-1.0", "5.5"])
def test_bad_gain_refused(master, value):
    r = run(master, gain=value)
    assert r.returncode == 1, r.stderr
    assert "parameter 'gain' = " in r.stderr + r.stdout


@pytest.mark.parametrize("value", ["two", "1.5", "2.5", "4.0", ".nan", "true"])
def test_wrong_type_refused(master, value):
    # roscpp's getParam(int&) rounds a double (2.5 -> 3) and makes NaN INT_MIN: refused instead
    r = run(master, count=value)
    assert r.returncode == 1
    assert "/probe/count' has the wrong type" in r.stderr + r.stdout


def test_good_values_start_and_unknown_warned(master):
    r = run(master, gain="1.5", count="4", gian="2.0")
    assert r.returncode == 0, r.stderr
    out = r.stderr + r.stdout
    assert "param_probe started: gain=1.5 count=4" in out
    assert "'/probe/gian' is not a parameter" in out
