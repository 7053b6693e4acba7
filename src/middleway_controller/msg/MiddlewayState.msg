# Every intermediate value of one controller cycle, for review, tests and visualisation.
# header.stamp: the controller cycle's time (sim time in replay).
Header header
uint8 MODE_DISENGAGED = 0
uint8 MODE_NORMAL = 1      # engaged, no valid VSL (outside the corridor or feed invalid): driver's set speed
uint8 MODE_VSL = 2         # v_des is the posted limit
uint8 MODE_MIDDLEWAY = 3   # v_pr - v_offset above the posted limit
uint8 MODE_CBF = 4         # u_safe < u_nom: the barrier overrides the others
# The paper's figure rule (ego speed against the posted limit v_gr): below v_gr - tol is
# CBF-Mode, within tol of v_gr is VSL-Mode, above v_gr + tol is Middleway-Mode. 1 mph: the
# resolution of the cluster's speed display and of the posted limit itself.
float64 PAPER_RULE_TOLERANCE_MPS = 0.44704
uint8 mode
string mode_name
bool engaged
float64 v_ego_mps
float64 v_pr_mps           # 0 when v_pr is none (as in the paper)
bool v_pr_valid
uint32 num_observations    # radar observations in the window behind v_pr
float64 v_vsl_mps          # NaN when no valid VSL
bool vsl_valid
float64 v_set_mps          # the driver's set speed
float64 v_offset_mps
float64 v_mid_mps
float64 v_des_mps
float64 v_ramp_mps
float64 u_nom_mps2
float64 u_safe_mps2        # +Inf when there is no lead (no constraint)
float64 u_mps2             # the command after the barrier, clamp and jerk limit
bool lead_valid
float64 gap_m
float64 v_lead_mps
bool stale_ego
bool stale_cruise
bool stale_radar
bool stale_vsl
bool stale_lead
bool command_published     # false when no command was sent this cycle (e.g. stale ego speed)
# --- added by the controller package (after the contract fields above) ---
float64 u_tg_mps2          # time-gap barrier bound (+Inf without lead)
float64 u_ca_mps2          # collision barrier bound (+Inf without lead or when disabled)
bool lead_stale_propagated # the lead used was propagated from a stale measurement
uint64 rejected_nonfinite  # inputs rejected for NaN/Inf since start (all inputs of the pipeline)
float64 pipeline_latency_s # wall time from the triggering VehicleState reaching the selector to this publication
float64 lead_age_s         # cycle time minus the stamp of the lead measurement used (NaN when none)
# --- forward-collision warning and hold-back (issue 12) ---
bool fcw                   # forward-collision warning / take-over request: the barrier cannot hold within the car's authority
string fcw_reason          # empty when no warning
bool hold_back             # lead information stale or never received: do not accelerate (not the barrier acting on a lead)
string hold_back_reason    # empty when not holding back
