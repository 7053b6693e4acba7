# Ego vehicle state decoded from SPEED (0xB4), WHEEL_SPEEDS (0xAA), GEAR_PACKET (0x3BC)
# and the pedal bits. header.stamp: receive time of the newest frame that changed it.
Header header
uint8 DRIVE_MODE_NORMAL = 0
uint8 DRIVE_MODE_SPORT = 1
uint8 DRIVE_MODE_ECO = 2
float64 speed_mps          # SPEED.SPEED, converted from km/h
float64 wheel_speed_fl_mps
float64 wheel_speed_fr_mps
float64 wheel_speed_rl_mps
float64 wheel_speed_rr_mps
uint8 drive_mode           # from GEAR_PACKET SPORT_ON / ECON_ON
bool brake_pressed         # PCM_CRUISE_2.BRAKE_PRESSED
bool gas_released          # PCM_CRUISE.GAS_RELEASED
