# Defaults of the middleway pipeline (the paper's / deployment's values). Loaded by
# launch/middleway.launch into each nodelet's private namespace; every value is also
# reconfigurable at run time (rosrun rqt_reconfigure rqt_reconfigure, or dynparam).
# The defaults live in the core structs; test/test_defaults.py fails when a value here differs.
prevailing_speed_estimator:
  window_s: 5.0
  min_observations: 100        # deployment: 100 detections = 5 track-seconds at the radar's 20 Hz
  min_distinct_tracks: 1
  min_long_dist_m: 1.0
  max_long_dist_m: 200.0
  max_abs_lat_dist_m: 12.0
  openpilot_score_hold: true
  score_hold_min: 50.0
  max_ego_age_s: 0.5
  car_state_min_rate_hz: 40.0   # /diagnostics only (TopicDiagnostic); start parameter
  car_state_max_rate_hz: 60.0
  car_state_max_stamp_age_s: 0.2
  radar_tracks_min_rate_hz: 15.0   # /diagnostics only (TopicDiagnostic); start parameter
  radar_tracks_max_rate_hz: 25.0
  radar_tracks_max_stamp_age_s: 0.2
speed_selector:
  offset_sport_mps: 2.0
  offset_normal_mps: 4.0
  offset_eco_mps: 6.0
  v_cap_mps: 32.0
  max_cruise_age_s: 0.5
  max_radar_age_s: 0.5
  max_vsl_age_s: 3.0
  car_state_min_rate_hz: 40.0   # /diagnostics only (TopicDiagnostic); start parameter
  car_state_max_rate_hz: 60.0
  car_state_max_stamp_age_s: 0.2
  cruise_min_rate_hz: 25.0   # /diagnostics only (TopicDiagnostic); start parameter
  cruise_max_rate_hz: 40.0
  cruise_max_stamp_age_s: 0.5
  vsl_state_min_rate_hz: 8.0   # /diagnostics only (TopicDiagnostic); start parameter
  vsl_state_max_rate_hz: 12.0
  vsl_state_max_stamp_age_s: 1.0
  prevailing_speed_min_rate_hz: 15.0   # /diagnostics only (TopicDiagnostic); start parameter
  prevailing_speed_max_rate_hz: 25.0
  prevailing_speed_max_stamp_age_s: 0.2
speed_controller:
  kp: 0.8
  nominal_accel_min_mps2: -3.0   # the deployment's nominal clamp; the barrier may use accel_min_mps2
  nominal_accel_max_mps2: 1.5
  ramp_up_mps2: 1.5
  ramp_down_mps2: 2.0
  cbf_k: 0.1
  cbf_t_min_s: 2.0
  cbf_s_min_m: 15.0
  collision_barrier: true
  cbf_k1: 0.5
  cbf_k2: 0.5
  lead_max_age_s: 0.5
  lead_stale_decel_mps2: 3.5
  accel_min_mps2: -3.5
  accel_max_mps2: 2.0
  jerk_limit_mps3: 5.0
  barrier_bypasses_jerk_limit: true
  standstill_speed_mps: 0.3
  standstill_hold_mps2: -1.0
  start_done_speed_mps: 3.0
  fcw_ttc_threshold_s: 6.0
  fcw_demand_persist_s: 0.0
  fcw_lead_accel_window_s: 0.5
  fcw_hold_s: 2.0
  cut_in_gap_drop_m: 5.0
  cut_in_window_s: 2.0
  cut_in_demand_mps2: -2.5
  max_ego_age_s: 0.2
  watchdog_rate_hz: 10.0
  speed_setpoint_min_rate_hz: 40.0   # /diagnostics only (TopicDiagnostic); start parameter
  speed_setpoint_max_rate_hz: 60.0
  speed_setpoint_max_stamp_age_s: 0.2
  lead_min_rate_hz: 4.0   # /diagnostics only (TopicDiagnostic); start parameter
  lead_max_rate_hz: 6.0
  lead_max_stamp_age_s: 0.5
