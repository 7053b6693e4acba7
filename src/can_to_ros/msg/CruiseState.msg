# Adaptive cruise state from PCM_CRUISE (0x1D2) and PCM_CRUISE_2 (0x1D3).
Header header
bool main_on               # PCM_CRUISE_2.MAIN_ON: the cruise system is switched on
bool engaged               # PCM_CRUISE.CRUISE_ACTIVE
uint8 cruise_state         # PCM_CRUISE.CRUISE_STATE, raw (>= 8: engaged, as the deployment used)
bool controls_allowed      # engaged, cruise_state >= 8, gas released and brake not pressed
float64 set_speed_mps      # PCM_CRUISE_2.SET_SPEED, the driver's set speed, from km/h (no truncation)
