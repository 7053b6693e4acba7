// Unit constants: the one C++ definition in the workspace. SI inside the stack; mph and miles
// at the edges (posted limits, mile markers). gps2vsl/VslState.msg carries the same values as
// message constants for Python; gps2vsl static_asserts that they agree.
#pragma once

namespace middleway {
namespace units {

constexpr double kMetersPerMile = 1609.344;  // international mile, exact
constexpr double kMpsPerMph = kMetersPerMile / 3600.0;  // 0.44704, exact
constexpr double kMphPerMps = 1.0 / kMpsPerMph;
constexpr double kMpsPerKph = 1.0 / 3.6;

}  // namespace units
}  // namespace middleway
