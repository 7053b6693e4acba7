// GPS fixes as the core sees them, their validation, and the libpanda/strym GPS CSV reader.
#pragma once

#include "gps2vsl/core/corridor.hpp"

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace gps2vsl {

struct GpsFix {
  double t_s;       // the fix's stamp
  LatLon position;
  int status;       // sensor_msgs/NavSatStatus: -1 no fix, 0 fix, 1 SBAS, 2 GBAS
};
constexpr int kStatusNoFix = -1;

enum class FixVerdict : std::uint8_t {
  Accepted,    // use it
  Reanchored,  // accepted after a confirmed jump: heading and gantry must start over
  NoFix,       // status no-fix
  NotFinite,   // NaN or infinite latitude/longitude/stamp
  OutOfRange,  // |lat| > 90 or |lon| > 180
  Jump,        // farther from the last accepted fix than the car could have driven
};
const char* to_string(FixVerdict v);

struct GpsCounters {
  std::uint64_t accepted = 0, reanchored = 0, no_fix = 0, not_finite = 0, out_of_range = 0, jump = 0;
  std::uint64_t rejected() const { return no_fix + not_finite + out_of_range + jump; }
};

struct GpsValidatorConfig {
  double max_speed_mps = 70.0;   // faster than this between fixes is a jump...
  double jump_slack_m = 500.0;   // ...beyond this allowance for GPS error
  int jump_confirm_fixes = 3;    // consistent fixes at the new place that confirm a real move
};

// Rejects unusable fixes and counts why. A jump (a fix kilometres away) is rejected unless
// the following fixes agree with it: after jump_confirm_fixes mutually consistent fixes the
// new position is taken (Reanchored), as after a long GPS outage or a replay restart.
// A stamp going backwards re-anchors too (a bag looping).
class GpsValidator {
 public:
  explicit GpsValidator(GpsValidatorConfig cfg = {}) : cfg_(cfg) {}
  FixVerdict check(const GpsFix& fix);
  const GpsCounters& counters() const { return counters_; }
  void reset() { has_last_ = false; candidates_ = 0; }

 private:
  bool plausible(const GpsFix& from, const GpsFix& to) const;
  GpsValidatorConfig cfg_;
  GpsCounters counters_;
  bool has_last_ = false;
  GpsFix last_{};
  GpsFix candidate_{};
  int candidates_ = 0;
};

// libpanda's GPS CSV (also read by strym): header
// `Gpstime,Status,Long,Lat,Alt,HDOP,PDOP,VDOP,Systime`, Gpstime in unix seconds, Status
// 'A' (active) or 'V' (void, no fix), CRLF line ends. Columns are found by header name.
struct GpsCsvLog {
  std::vector<GpsFix> fixes;
  std::size_t bad_lines = 0;
  std::vector<std::string> errors;  // the first few bad lines, with line numbers
};
GpsCsvLog read_gps_csv(std::istream& in);  // throws if the header lacks Gpstime/Status/Long/Lat

}  // namespace gps2vsl
