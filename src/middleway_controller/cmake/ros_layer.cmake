# ROS layer (filled below)
