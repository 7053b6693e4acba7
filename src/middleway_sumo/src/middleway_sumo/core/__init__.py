"""ROS-free core: corridor data, SUMO network and demand, radar, the run loop, metrics."""
