"""The node's defaults are written once, in gps2vsl::NodeConfig (printed by gps2vsl_print_defaults).
Every other place that states one must agree with it: launch/gps2vsl_params.yaml, the
arguments of launch/gps2vsl.launch that set parameters, and any dynamic_reconfigure .cfg."""
import glob
import json
import os
import subprocess
import xml.etree.ElementTree as ET

from middleway_common.defaults_check import cfg_defaults, compare, yaml_params

PKG = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def core_defaults():
    out = subprocess.run([os.environ["GPS2VSL_PRINT_DEFAULTS"]], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_params_yaml_agrees_with_the_core():
    core = core_defaults()
    problems = compare(core, yaml_params(os.path.join(PKG, "launch", "gps2vsl_params.yaml")), "gps2vsl_params.yaml")
    assert not problems, "\n".join(problems)


def test_params_yaml_states_every_numeric_parameter():
    # The yaml is the template a user edits: each numeric parameter is in it.
    core = core_defaults()
    numeric = {k for k, v in core.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    missing = numeric - set(yaml_params(os.path.join(PKG, "launch", "gps2vsl_params.yaml")))
    assert not missing, f"not in gps2vsl_params.yaml: {sorted(missing)}"


def launch_arg_defaults(path):
    """{parameter: default of the launch arg that sets it} for <param name=P value="$(arg A)"/>."""
    root = ET.parse(path).getroot()
    args = {a.get("name"): a.get("default") for a in root.iter("arg") if a.get("default") is not None}
    out = {}
    for p in root.iter("param"):
        value = p.get("value", "")
        if value.startswith("$(arg ") and value.endswith(")"):
            arg = value[len("$(arg "):-1].strip()
            if arg in args:
                out[p.get("name")] = yaml_scalar(args[arg])
    return out


def yaml_scalar(text):
    import yaml
    return yaml.safe_load(text) if text != "" else ""


def test_launch_arg_defaults_agree_with_the_core():
    core = core_defaults()
    declared = launch_arg_defaults(os.path.join(PKG, "launch", "gps2vsl.launch"))
    assert declared, "no <param value=\"$(arg ...)\"/> found: the parser lost track of the launch file"
    problems = compare(core, declared, "gps2vsl.launch")
    assert not problems, "\n".join(problems)


def test_every_cfg_agrees_with_the_core():
    core = core_defaults()
    problems = []
    for cfg in glob.glob(os.path.join(PKG, "cfg", "*.cfg")):
        problems += compare(core, cfg_defaults(cfg), os.path.basename(cfg))
    assert not problems, "\n".join(problems)
