cmake_minimum_required(VERSION 3.16)
project(vsl_viz)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# The roadside-radar latency analysis (issue: why on-board sensing) keeps its targets apart.
include(cmake/rds_latency.cmake OPTIONAL)
