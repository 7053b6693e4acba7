# The variable speed limit that applies to the car now, published by gps2vsl.
# header.stamp: the stamp of the GPS fix this state was computed from.
Header header
uint8 DIRECTION_UNKNOWN = 0
uint8 DIRECTION_EAST = 1
uint8 DIRECTION_WEST = 2
# Unit constants for Python (C++: middleway_common/units.h; gps2vsl static_asserts they agree).
float64 MPS_PER_MPH = 0.44704
float64 METERS_PER_MILE = 1609.344
bool in_corridor               # inside the I-24 SMART corridor polygon
uint8 direction                # direction of travel from the GPS track
int32 gantry_id                # the relevant gantry (vsl_id of the gantry table), -1 when none
float64 gantry_mile_marker     # NaN when no gantry
float64 vehicle_mile_marker    # the car projected on the corridor's mile-marker line, NaN outside
float64 distance_to_gantry_m   # along the road, positive while the gantry is ahead, NaN when none
float64 posted_limit_mps       # the gantry's posted limit, NaN when unknown
float64 posted_limit_mph       # the same as posted, for display
bool valid                     # a posted limit for the relevant gantry, fresh enough to use
float64 age_s                  # age of the posted limit (now - time it was fetched), NaN when none
string invalid_reason          # empty when valid: e.g. "outside corridor", "no gantry", "feed stale: timeout"
