# Internal (estimator -> selector): the prevailing speed after one radar cycle.
# header.stamp: the radar cycle's stamp.
Header header
float64 v_pr_mps             # 0 when none (too few observations), as in the paper
bool valid
uint32 num_observations      # faster-than-ego observations of valid tracks in the window
uint32 num_distinct_tracks
float64 window_s
uint64 rejected_nonfinite    # radar cycles / tracks dropped for NaN or Inf, since start
