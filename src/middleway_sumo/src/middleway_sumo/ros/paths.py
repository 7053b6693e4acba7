"""Where the corridor tables and middleway_sim's schedule tool are (devel or install space)."""
import os

import rospkg


def package_path(name):
    return rospkg.RosPack().get_path(name)


def gantries_csv():
    return os.path.join(package_path("gps2vsl"), "data", "gantries.csv")


def rds_csv(day="2024-07-08"):
    return os.path.join(package_path("vsl_viz"), "data", "rds", day + ".csv")


def derive_vsl_schedule_tool():
    import catkin.find_in_workspaces as fw  # noqa: E402 (catkin's own lookup of built tools)
    found = fw.find_in_workspaces(project="middleway_sim", path="derive_vsl_schedule", search_dirs=["libexec"])
    if not found:
        raise RuntimeError("middleway_sim's derive_vsl_schedule not found in the workspace (build middleway_sim; "
                           "an install space needs middleway_sim to install it)")
    return found[0]


def reference_road_stepper():
    """The benchmark's SUMO-alone reference road in libsumo (src/tools/reference_road_stepper.cpp)."""
    import catkin.find_in_workspaces as fw  # noqa: E402
    found = fw.find_in_workspaces(project="middleway_sumo", path="reference_road_stepper", search_dirs=["libexec"])
    if not found:
        raise RuntimeError("middleway_sumo's reference_road_stepper not found in the workspace (build middleway_sumo)")
    return found[0]
