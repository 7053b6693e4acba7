# catkin_python_setup() installs the vsl_viz Python package (report, RDS latency analysis).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["vsl_viz"], package_dir={"": "src"}))
