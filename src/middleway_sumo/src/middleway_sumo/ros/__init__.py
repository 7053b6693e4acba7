"""ROS-side helpers: where the workspace's data and tools are (package paths)."""
