# The lead vehicle as the car's own ACC sees it (DSU_CRUISE 0x365).
Header header
bool valid                 # false when the DBC's no-lead value is sent (LEAD_DISTANCE 252 m)
float64 distance_m         # bumper-to-bumper gap
float64 rel_speed_mps      # lead speed minus ego speed
