# One raw CAN frame as received (or as sent), for recording and replay.
# header.stamp: the time the frame was received (kernel receive time on SocketCAN,
# the logged time for log replay, the simulated time in the simulator).
Header header
uint8 bus            # bus index (0 powertrain on the RAV4, 1 radar, as in libpanda logs)
uint32 id            # arbitration id (11 or 29 bit)
bool is_extended
bool is_error        # an error frame (id holds the error class)
uint8 dlc
uint8[] data
