# Internal (selector -> controller): the multiplexer's output for one ego-speed message.
# header.stamp: the stamp of the VehicleState that triggered this cycle.
Header header
time input_received          # wall time at which that VehicleState reached the selector (latency measurement)
uint8 mode                   # MiddlewayState MODE_* before the barrier
bool engaged
uint8 drive_mode
float64 v_ego_mps
float64 v_pr_mps
bool v_pr_valid
uint32 num_observations
float64 v_vsl_mps            # NaN when no valid VSL
bool vsl_valid
float64 v_set_mps
float64 v_offset_mps
float64 v_mid_mps
float64 v_des_mps
bool stale_cruise
bool stale_radar
bool stale_vsl
uint64 rejected_nonfinite   # inputs rejected for NaN/Inf so far by the estimator and the selector
