"""vsl_viz: rviz markers, post-drive report and the roadside-radar latency analysis."""
