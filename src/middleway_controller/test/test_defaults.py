"""The defaults live in the core structs only: cfg/*.cfg and config/middleway.yaml must agree
with them (values, and the .cfg's min/max with the documented ranges of core/params.h), and
every parameter of a nodelet must be in its .cfg (reconfigurable) except watchdog_rate_hz.
The core side comes from middleway_controller_print_defaults (env PRINT_DEFAULTS)."""
import json
import os
import subprocess

from middleway_common.defaults_check import cfg_defaults, compare, yaml_params

PKG = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NODES = {"prevailing_speed_estimator": "Estimator.cfg", "speed_selector": "Selector.cfg",
         "speed_controller": "Controller.cfg"}
NOT_RECONFIGURABLE = {"watchdog_rate_hz"}  # the timer's rate, set at start
# The inputs' TopicDiagnostic parameters (core/input_rates.h) are set at start too.
INPUT_RATE_SUFFIXES = ("_min_rate_hz", "_max_rate_hz", "_max_stamp_age_s")


def reconfigurable(name):
    return name not in NOT_RECONFIGURABLE and not name.endswith(INPUT_RATE_SUFFIXES)


def core_tables():
    out = subprocess.run([os.environ["PRINT_DEFAULTS"]], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def test_every_node_has_a_table():
    assert set(core_tables()) == set(NODES)


def test_cfg_defaults_and_ranges_agree_with_the_core():
    problems = []
    for node, cfg in NODES.items():
        table = core_tables()[node]
        path = os.path.join(PKG, "cfg", cfg)
        declared = cfg_defaults(path)
        problems += compare({k: v["default"] for k, v in table.items()}, declared, path)
        for name, entry in table.items():
            if not reconfigurable(name):
                assert name not in declared, name
                continue
            if name not in declared:
                problems.append("%s: '%s' missing (not reconfigurable)" % (path, name))
                continue
            if entry["kind"] != "flag":
                for key in ("min", "max"):
                    if declared[name][key] != entry[key]:
                        problems.append("%s: '%s' %s = %r, the documented range says %r"
                                        % (path, name, key, declared[name][key], entry[key]))
    assert problems == [], "\n".join(problems)


def test_yaml_agrees_with_the_core():
    path = os.path.join(PKG, "config", "middleway.yaml")
    problems = []
    for node in NODES:
        table = core_tables()[node]
        declared = yaml_params(path, node)
        problems += compare({k: v["default"] for k, v in table.items()}, declared, path + ":" + node)
        problems += ["%s:%s: '%s' missing" % (path, node, k) for k in table if k not in declared]
    assert problems == [], "\n".join(problems)


def test_the_check_sees_a_drifted_default(tmp_path):
    # the comparison itself can fail: a yaml with one drifted value
    path = tmp_path / "drift.yaml"
    path.write_text("speed_controller:\n  kp: 0.9\n")
    table = core_tables()["speed_controller"]
    problems = compare({k: v["default"] for k, v in table.items()}, yaml_params(str(path), "speed_controller"),
                       str(path))
    assert len(problems) == 1 and "'kp' = 0.9" in problems[0]
