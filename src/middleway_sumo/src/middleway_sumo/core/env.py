"""Finds the project venv's SUMO (the eclipse-sumo wheel: its binaries, and the libsumocpp that
the C++ run links) and makes its Ray importable from the ROS python (/usr/bin/python3).

Both are the same CPython 3.11, so the venv's site-packages can be appended to sys.path (after
the system's, so ROS and Debian's numpy/matplotlib keep precedence). PYTHONPATH is set too,
so Ray's worker processes see the same paths.
"""
import os
import sys
from pathlib import Path


def venv_site_packages():
    candidates = []
    if os.environ.get("MW_VENV"):
        candidates.append(Path(os.environ["MW_VENV"]))
    here = Path(__file__).resolve()
    candidates += [p / ".venv" for p in here.parents]
    for venv in candidates:
        site = venv / "lib" / ("python%d.%d" % sys.version_info[:2]) / "site-packages"
        if (site / "sumo" / "bin" / "sumo").is_file():
            return site.resolve()
    return None


def setup():
    site = venv_site_packages()
    if site is None:
        raise RuntimeError("SUMO (eclipse-sumo) not found: install requirements.txt into the project venv "
                           "(.venv, scripts/setup.sh) or set MW_VENV")
    if str(site) not in sys.path:
        sys.path.append(str(site))
    paths = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    for p in sys.path:
        if p and p not in paths and (p.endswith("dist-packages") or p.endswith("site-packages")):
            paths.append(p)
    os.environ["PYTHONPATH"] = os.pathsep.join(paths)
    os.environ.setdefault("SUMO_HOME", str(site / "sumo"))
    return site


def sumo_binary(name):
    return str(venv_site_packages() / "sumo" / "bin" / name)
