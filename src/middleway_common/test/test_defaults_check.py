"""defaults_check against hand-written .cfg and yaml files with known disagreements."""
import textwrap

from middleway_common import defaults_check as dc

CFG = textwrap.dedent('''
    from dynamic_reconfigure.parameter_generator_catkin import ParameterGenerator, double_t, int_t, bool_t
    gen = ParameterGenerator()
    gen.add("kp", double_t, 0, "gain", 0.8, 0.0, 5.0)
    gen.add("window_s", double_t, 0, "window", default=5.0, min=0.5, max=60.0)
    gen.add("enabled", bool_t, 0, "on", True)
    exit(gen.generate("pkg", "node", "Thing"))
''')


def test_cfg_defaults_positional_and_keyword(tmp_path):
    p = tmp_path / "Thing.cfg"
    p.write_text(CFG)
    got = dc.cfg_defaults(str(p))
    assert got["kp"] == {"default": 0.8, "min": 0.0, "max": 5.0}
    assert got["window_s"] == {"default": 5.0, "min": 0.5, "max": 60.0}
    assert got["enabled"]["default"] is True


def test_compare_finds_each_disagreement(tmp_path):
    p = tmp_path / "Thing.cfg"
    p.write_text(CFG)
    core = {"kp": 0.8, "window_s": 4.0, "enabled": True}
    problems = dc.compare(core, dc.cfg_defaults(str(p)), "Thing.cfg")
    assert problems == ["Thing.cfg: 'window_s' = 5.0, the core default is 4.0"]


def test_compare_unknown_name_and_yaml_nesting(tmp_path):
    p = tmp_path / "p.yaml"
    p.write_text("node:\n  kp: 0.8\n  feed:\n    url: http://x\n  typo_s: 1\n")
    flat = dc.yaml_params(str(p), namespace="node")
    assert flat == {"kp": 0.8, "feed/url": "http://x", "typo_s": 1}
    problems = dc.compare({"kp": 0.8, "feed/url": "http://x"}, flat, "p.yaml")
    assert problems == ["p.yaml: 'typo_s' is not a parameter of the core config"]


def test_numbers_compare_across_int_and_float():
    assert dc.compare({"n": 10}, {"n": 10.0}, "f") == []
    assert dc.compare({"n": 10}, {"n": 11}, "f") != []
