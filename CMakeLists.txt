# The middleway catkin workspace. The repository root is the workspace: packages live in
# src/, and this file is catkin's toplevel (what catkin_init_workspace would link as
# src/CMakeLists.txt), so `catkin_make --source .` (scripts/build.sh) builds everything.
cmake_minimum_required(VERSION 3.16)
project(middleway_workspace)

set(CATKIN_TOPLEVEL TRUE)
# Tells catkin's config to load its whole workspace machinery (all.cmake), as toplevel.cmake does.
set(CATKIN_TOPLEVEL_FIND_PACKAGE TRUE)
find_package(catkin REQUIRED NO_POLICY_SCOPE)
unset(CATKIN_TOPLEVEL_FIND_PACKAGE)
catkin_workspace()
