# Longitudinal acceleration request from the controller to the car (sent as ACC_CONTROL 0x343).
# header.stamp: the time of the inputs the command was computed from; can_to_ros refuses
# commands older than its max_command_age_s.
Header header
float64 accel_mps2
bool fcw                   # forward-collision warning / take-over request: sound the cluster's chime
