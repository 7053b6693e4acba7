// Unit conversions at the edges of the simulator (SI inside).
#pragma once

namespace middleway_sim {

constexpr double kMetersPerMile = 1609.344;
constexpr double kMpsPerMph = 0.44704;
constexpr double kMpsPerKph = 1.0 / 3.6;

inline double mph_to_mps(double mph) { return mph * kMpsPerMph; }
inline double mps_to_mph(double mps) { return mps / kMpsPerMph; }
inline double kph_to_mps(double kph) { return kph * kMpsPerKph; }
inline double mps_to_kph(double mps) { return mps / kMpsPerKph; }

}  // namespace middleway_sim
