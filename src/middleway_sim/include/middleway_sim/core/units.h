// Unit conversions at the edges of the simulator (SI inside). The constants are the workspace's
// one definition (middleway_common/units.h); these are the simulator's spellings of them.
#pragma once

#include <middleway_common/units.h>

namespace middleway_sim {

using middleway::units::kMetersPerMile;
using middleway::units::kMpsPerKph;
using middleway::units::kMpsPerMph;

inline double mph_to_mps(double mph) { return mph * kMpsPerMph; }
inline double mps_to_mph(double mps) { return mps / kMpsPerMph; }
inline double kph_to_mps(double kph) { return kph * kMpsPerKph; }
inline double mps_to_kph(double mps) { return mps / kMpsPerKph; }

}  // namespace middleway_sim
