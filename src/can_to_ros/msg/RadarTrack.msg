# One of the 16 radar tracks (TRACK_A_i 0x180+i with TRACK_B_i 0x190+i).
uint8 index                # 0..15
bool valid                 # TRACK_A.VALID as the radar sent it (consumers add their own range checks)
bool new_track             # TRACK_A.NEW_TRACK
float64 long_dist_m        # longitudinal distance ahead of the radar
float64 lat_dist_m         # lateral distance, positive to the left
float64 rel_speed_mps      # track speed minus ego speed
float64 rel_accel_mps2     # TRACK_B.REL_ACCEL (NaN when TRACK_B was not received this cycle)
float64 score              # TRACK_B.SCORE (NaN when not received)
