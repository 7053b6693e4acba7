"""The one way for tests and tools to find the workspace's launch/ and bags/: through the
middleway_common package (symlinks in the source tree, installed copies in install space)."""
import os

import rospkg


def _share():
    return rospkg.RosPack().get_path("middleway_common")


def bag_path(name):
    return os.path.join(_share(), "bags", name)


def launch_path(name):
    return os.path.join(_share(), "launch", name)
