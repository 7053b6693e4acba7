# Ground truth of the simulator at one step (what no sensor of the stack sees exactly).
# header.stamp: simulated time.
Header header
float64 sim_time_s            # seconds since the drive started (header.stamp - that start)
float64 ego_position_m        # along the westbound road from the start
float64 ego_mile_marker
float64 ego_speed_mps
float64 ego_accel_mps2        # realised (after actuator lag and drag)
float64 accel_request_mps2    # the ACC_CONTROL command the car is following (0 when not engaged)
bool cruise_engaged
bool lead_present             # a vehicle ahead in the ego's lane
int32 lead_id
float64 gap_m                 # bumper-to-bumper gap to it (+Inf when none)
float64 lead_speed_mps
float64 time_headway_s        # gap / ego speed (+Inf when none or standing)
bool collision                # the gap reached zero at this step
uint32 collisions             # collisions so far
float64 posted_limit_mph      # the derived schedule's limit at the gantry the ego is under (NaN none)
float64 field_speed_mps       # the RDS field's speed at the ego (its lane)
string events                 # scenario events active now (e.g. "gps_loss,radar_dropout")
