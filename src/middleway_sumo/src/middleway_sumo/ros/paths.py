"""Where the corridor tables and middleway_sim's schedule tool are (devel or install space)."""
import os

import rospkg


def package_path(name):
    return rospkg.RosPack().get_path(name)


def gantries_csv():
    return os.path.join(package_path("gps2vsl"), "data", "gantries.csv")


def rds_csv(day="2024-07-08"):
    return os.path.join(package_path("vsl_viz"), "data", "rds", day + ".csv")


def built_tool(project, name):
    """A package's built executable (lib/PROJECT in the devel or install space), by catkin's own
    lookup of built tools."""
    import catkin.find_in_workspaces as fw  # noqa: E402
    found = fw.find_in_workspaces(project=project, path=name, search_dirs=["libexec"])
    if not found:
        raise RuntimeError("%s's %s not found in the workspace (build %s; an install space needs %s to "
                           "install it)" % (project, name, project, project))
    return found[0]


def derive_vsl_schedule_tool():
    return built_tool("middleway_sim", "derive_vsl_schedule")


def reference_road_stepper():
    """The benchmark's SUMO-alone reference road in libsumo (src/tools/reference_road_stepper.cpp)."""
    return built_tool("middleway_sumo", "reference_road_stepper")
