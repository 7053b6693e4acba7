"""One definition each: the rviz palette (C++, vsl_viz_print_defaults) is the report's
(vsl_viz/palette.py), and the defaults that drive_markers.launch names in its docs are the
core's (include/vsl_viz/core/drive_markers_config.h). Runs with /usr/bin/python3."""
import json
import os
import re
import subprocess
import xml.etree.ElementTree as ET

import pytest

from middleway_controller.msg import MiddlewayState
from vsl_viz import palette

HERE = os.path.dirname(os.path.abspath(__file__))
LAUNCH = os.path.join(HERE, "..", "launch", "drive_markers.launch")


@pytest.fixture(scope="module")
def core():
    exe = os.environ["VSL_VIZ_PRINT_DEFAULTS"]
    return json.loads(subprocess.run([exe], capture_output=True, text=True, check=True).stdout)


def test_rviz_and_report_share_the_palette(core):
    for mode in (MiddlewayState.MODE_DISENGAGED, MiddlewayState.MODE_NORMAL, MiddlewayState.MODE_VSL,
                 MiddlewayState.MODE_MIDDLEWAY, MiddlewayState.MODE_CBF):
        assert core["mode_rgb"][str(mode)] == pytest.approx(list(palette.RGB[mode]), abs=1e-6), mode
    assert core["fcw_rgb"] == pytest.approx(list(palette.FCW_RGB), abs=1e-6)
    assert core["hold_back_rgb"] == pytest.approx(list(palette.HOLD_BACK_RGB), abs=1e-6)


def test_the_papers_colours_by_name():
    assert palette.MODE_COLORS[MiddlewayState.MODE_CBF] == palette.PAPER_COLORS["CBF-Mode"]
    r, g, b = palette.RGB[MiddlewayState.MODE_CBF]
    assert r > 0.8 and g < 0.2 and b < 0.2  # red
    r, g, b = palette.RGB[MiddlewayState.MODE_VSL]
    assert g > 0.6 and r < 0.2 and b < 0.3  # green
    r, g, b = palette.RGB[MiddlewayState.MODE_MIDDLEWAY]
    assert b > 0.6 and r > 0.4 and g < 0.3  # purple


def test_launch_sets_nothing_by_default_and_its_docs_name_the_core_defaults(core):
    root = ET.parse(LAUNCH).getroot()
    args = {a.get("name"): a for a in root.iter("arg")}
    params = core["params"]
    checked = 0
    for name in ("rate_hz", "gantry_radius_m", "gantry_table", "mile_marker_line"):
        assert name in params, name
        assert args[name].get("default") == "", name  # an empty argument sets no parameter
        m = re.search(r"core default ([0-9.]+)", args[name].get("doc", ""))
        if m:
            assert float(m.group(1)) == pytest.approx(params[name]), name
            checked += 1
    assert checked == 2
    # every parameter the launch file sets is one the node reads
    for p in root.iter("param"):
        assert p.get("name").split("/", 1)[1] in params, p.get("name")
