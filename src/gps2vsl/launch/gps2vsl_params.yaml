# gps2vsl parameters for editing (README.md gives each range). The defaults are gps2vsl::NodeConfig's:
# gps2vsl_pytest_defaults fails when a value here differs. Feed URL, layout and TLS come from the launch args.
feed_id_field: 2          # deployed layout: 0-based field of the gantry id
feed_mph_field: 9         # deployed layout: 0-based field of the posted mph
fetch_period_s: 5.0       # plus a fetch on every gantry change
staleness_s: 15.0         # last good limit kept this long, then the state is invalid
connect_timeout_s: 2.0
total_timeout_s: 3.0
max_body_bytes: 1048576
min_mph: 30
max_mph: 70
step_mph: 5
publish_rate_hz: 10.0
gps_timeout_s: 2.0
heading_min_distance_m: 15.0
direction_max_angle_deg: 60.0
gantry_range_m: 241.4016  # 0.15 mile
gps_max_speed_mps: 70.0
gps_jump_slack_m: 500.0
gps_fix_min_rate_hz: 4.0       # /gps/fix on /diagnostics: rate below this WARN (none: ERROR)
gps_fix_max_rate_hz: 12.0      # rate above this WARN
gps_fix_max_stamp_age_s: 1.0   # header stamp older (or this far ahead) at receipt: ERROR
