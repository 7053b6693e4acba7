"""Issue 11: the gps2vsl node (the standalone node of the nodelet) refuses to start on any bad
numeric parameter: NaN, +inf, -inf, a negative and an out-of-range value of each, and zero
where zero is not allowed (a total_timeout_s of 0 would mean "no timeout" to libcurl). It exits
1 naming the parameter. It starts with its defaults, with every value at the edges of its
range, and warns about a parameter it does not know.

The ranges below are README.md's parameter table, written here by hand (not read from the code)."""
import os
import re
import signal
import subprocess
import tempfile
import time

import pytest
from middleway_common.refusal import private_master

NODE = os.environ["GPS2VSL_NODE"]
NAME = "gps2vsl_probe"

# name: (kind, low, high, low bound open): [low, high], or (low, high] when open
RANGES = {
    "fetch_period_s": ("float", 0.1, 600.0, False),
    "staleness_s": ("float", 0.0, 600.0, True),
    "connect_timeout_s": ("float", 0.01, 60.0, False),
    "total_timeout_s": ("float", 0.01, 120.0, False),
    "publish_rate_hz": ("float", 0.1, 100.0, False),
    "gps_timeout_s": ("float", 0.0, 60.0, True),
    "heading_min_distance_m": ("float", 0.0, 1000.0, True),
    "direction_max_angle_deg": ("float", 1.0, 89.0, False),
    "gantry_range_m": ("float", 0.0, 1609.344, True),  # up to one mile
    "gps_max_speed_mps": ("float", 0.0, 100.0, True),
    "gps_jump_slack_m": ("float", 0.0, 10000.0, False),
    "feed_id_field": ("int", 0, 1000, False),
    "feed_mph_field": ("int", 0, 1000, False),
    "max_body_bytes": ("int", 1024, 67108864, False),
    "min_mph": ("int", 1, 100, False),
    "max_mph": ("int", 1, 100, False),
    "step_mph": ("int", 1, 50, False),
}


@pytest.fixture(scope="module")
def master():
    with private_master() as env:
        yield dict(env, ROS_LOG_DIR=tempfile.mkdtemp(prefix="gps2vsl_params_"))


def set_params(env, params):
    subprocess.run(["rosparam", "delete", "/" + NAME], env=env, capture_output=True)
    if params:
        # As a launch file's yaml would give them (.nan, .inf are YAML floats).
        text = "".join(f"{name}: {value}\n" for name, value in params.items())
        subprocess.run(["rosparam", "load", "-", "/" + NAME], env=env, input=text, text=True, check=True)


def refused(env, params):
    set_params(env, params)
    try:
        r = subprocess.run([NODE, f"__name:={NAME}"], env=env, capture_output=True, text=True, timeout=20)
    except subprocess.TimeoutExpired as e:
        return None, f"still running after 20 s (it started): {e.stderr}"
    return r.returncode, r.stdout + r.stderr


def started(env, params, seconds=2.0):
    """Runs the node; it must still be up after `seconds`, then stop cleanly on SIGINT."""
    set_params(env, params)
    proc = subprocess.Popen([NODE, f"__name:={NAME}"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    time.sleep(seconds)
    alive = proc.poll() is None
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=30)
    return alive, proc.returncode, out


def bad_value(kind, lo, hi, low_open, what):
    """(yaml text, the value as the message shows it, or None for a type error), or None when
    `what` is not a bad value for this parameter."""
    if kind == "float":
        table = {
            "nan": (".nan", "nan"), "inf": (".inf", "inf"), "-inf": ("-.inf", "-inf"),
            "negative": ("-1.0", "-1"),
            "above": (repr(hi * 1.001), f"{hi * 1.001:.15g}"),
            "zero": ("0.0", "0") if (low_open or lo > 0) else None,
            "below": (repr(lo / 2), f"{lo / 2:.15g}") if lo > 0 else None,
            "fraction": None,
        }
    else:
        wrong = None  # a float for an integer is a wrong type: never rounded or truncated
        table = {
            "nan": (".nan", wrong), "inf": (".inf", wrong), "-inf": ("-.inf", wrong),
            "negative": ("-1", "-1"),
            "above": (str(hi + 1), str(hi + 1)),
            "zero": ("0", "0") if lo > 0 else None,
            "below": (str(lo - 1), str(lo - 1)) if lo > 1 else None,
            "fraction": (f"{lo + 0.5}", wrong),
        }
    return table[what]


def named(out, name, shown):
    if shown is None:
        return f"parameter '/{NAME}/{name}' has the wrong type" in out
    return re.search(rf"parameter '(/{NAME}/)?{name}' = {re.escape(shown)}:", out) is not None


KINDS = ["nan", "inf", "-inf", "negative", "above", "zero", "below", "fraction"]


@pytest.mark.parametrize("what", KINDS)
def test_every_parameter_refuses_a_bad_value(master, what):
    # All parameters bad at once: the refusal lists every violation, so each must be named.
    bad = {name: bad_value(*spec, what) for name, spec in RANGES.items()}
    bad = {name: v for name, v in bad.items() if v is not None}
    assert bad
    rc, out = refused(master, {name: text for name, (text, _) in bad.items()})
    assert rc == 1, out
    assert "refusing to start" in out, out
    missing = [f"{name}={text}" for name, (text, shown) in bad.items() if not named(out, name, shown)]
    assert not missing, f"not named in the refusal: {missing}\n{out}"


@pytest.mark.parametrize("name", list(RANGES))
def test_one_nan_alone_is_refused(master, name):
    text, shown = bad_value(*RANGES[name], "nan")
    rc, out = refused(master, {name: text})
    assert rc == 1, out
    assert named(out, name, shown), out


def test_zero_total_timeout_is_refused(master):
    # libcurl reads a timeout of 0 as "no timeout at all"
    rc, out = refused(master, {"total_timeout_s": "0.0"})
    assert rc == 1, out
    assert "parameter 'total_timeout_s' = 0: must be a finite number in [0.01, 120]" in out, out


@pytest.mark.parametrize("params,named", [
    ({"min_mph": "70", "max_mph": "30"}, "parameter 'min_mph' = 70: must not exceed max_mph = 30"),
    ({"connect_timeout_s": "5.0", "total_timeout_s": "3.0"}, "parameter 'connect_timeout_s' = 5: must not exceed total_timeout_s = 3"),
    ({"feed_id_field": "9"}, "parameters 'feed_id_field' and 'feed_mph_field' = 9"),
    ({"staleness_s": "4.0"}, "parameter 'staleness_s' = 4: must be at least fetch_period_s = 5"),
    ({"feed_url": "ftp://127.0.0.1/vsl"}, "parameter 'feed_url' = 'ftp://127.0.0.1/vsl'"),
    ({"feed_layout": "xml"}, "parameter 'feed_layout' = 'xml'"),
    ({"staleness_s": "fifteen"}, f"parameter '/{NAME}/staleness_s' has the wrong type"),
    ({"verify_tls": "3"}, f"parameter '/{NAME}/verify_tls' has the wrong type"),
    ({"gantries_file": "/nonexistent/gantries.csv"}, "gps2vsl: cannot load the corridor data"),
])
def test_bad_combination_refused(master, params, named):
    rc, out = refused(master, params)
    assert rc == 1, out
    assert named in out, out


def test_starts_with_defaults_and_warns_about_unknown_parameters(master):
    alive, rc, out = started(master, {"gantry_rnage_m": "300.0"})
    assert alive, out
    assert rc == 0, out
    assert f"parameter '/{NAME}/gantry_rnage_m' is not a parameter" in out, out
    assert "refusing" not in out


def edge(which):
    params = {}
    for name, (kind, lo, hi, low_open) in RANGES.items():
        v = (lo + 1e-3 if low_open else lo) if which == "low" else hi
        params[name] = repr(float(v)) if kind == "float" else str(v)
    # The rules across parameters hold at both edges except these two:
    params["feed_mph_field"] = "1" if which == "low" else "999"  # not the id's field
    if which == "low":
        params["staleness_s"] = params["fetch_period_s"]  # at least one fetch period
        params["total_timeout_s"] = params["connect_timeout_s"]
    return params


@pytest.mark.parametrize("which", ["low", "high"])
def test_starts_at_the_edges_of_every_range(master, which):
    alive, rc, out = started(master, edge(which))
    assert alive, out
    assert rc == 0, out
