cmake_minimum_required(VERSION 3.16)
project(vsl_viz)

find_package(catkin REQUIRED)
catkin_package()
