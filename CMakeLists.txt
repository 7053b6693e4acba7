# The middleway catkin workspace. The repository root is the workspace: packages live in
# src/, and this file is catkin's toplevel (what catkin_init_workspace would link as
# src/CMakeLists.txt), so `catkin_make --source .` (scripts/build.sh) builds everything.
cmake_minimum_required(VERSION 3.16)
project(middleway_workspace)

set(CATKIN_TOPLEVEL TRUE)
find_package(catkin REQUIRED)
catkin_workspace()
