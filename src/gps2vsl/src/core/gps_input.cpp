#include "gps2vsl/core/gps_input.hpp"

#include <GeographicLib/Geodesic.hpp>

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace gps2vsl {

const char* to_string(FixVerdict v) {
  switch (v) {
    case FixVerdict::Accepted: return "accepted";
    case FixVerdict::Reanchored: return "re-anchored after a jump";
    case FixVerdict::NoFix: return "no fix";
    case FixVerdict::NotFinite: return "not finite";
    case FixVerdict::OutOfRange: return "latitude/longitude out of range";
    case FixVerdict::Jump: return "jump";
  }
  return "?";
}

bool GpsValidator::plausible(const GpsFix& from, const GpsFix& to) const {
  double d_m;
  GeographicLib::Geodesic::WGS84().Inverse(from.position.lat_deg, from.position.lon_deg,
                                           to.position.lat_deg, to.position.lon_deg, d_m);
  const double dt_s = std::max(0.0, to.t_s - from.t_s);
  return d_m <= cfg_.jump_slack_m + cfg_.max_speed_mps * dt_s;
}

FixVerdict GpsValidator::check(const GpsFix& fix) {
  if (fix.status <= kStatusNoFix) {
    ++counters_.no_fix;
    return FixVerdict::NoFix;
  }
  if (!std::isfinite(fix.t_s) || !std::isfinite(fix.position.lat_deg) || !std::isfinite(fix.position.lon_deg)) {
    ++counters_.not_finite;
    return FixVerdict::NotFinite;
  }
  if (std::abs(fix.position.lat_deg) > 90.0 || std::abs(fix.position.lon_deg) > 180.0) {
    ++counters_.out_of_range;
    return FixVerdict::OutOfRange;
  }
  if (!has_last_ || fix.t_s < last_.t_s) {
    const bool was_anchored = has_last_;
    has_last_ = true;
    last_ = fix;
    candidates_ = 0;
    if (was_anchored) {
      ++counters_.reanchored;
      return FixVerdict::Reanchored;
    }
    ++counters_.accepted;
    return FixVerdict::Accepted;
  }
  if (plausible(last_, fix)) {
    last_ = fix;
    candidates_ = 0;
    ++counters_.accepted;
    return FixVerdict::Accepted;
  }
  // A jump: believe it only once the next fixes agree with each other.
  if (candidates_ > 0 && plausible(candidate_, fix)) {
    ++candidates_;
  } else {
    candidates_ = 1;
  }
  candidate_ = fix;
  if (candidates_ >= cfg_.jump_confirm_fixes) {
    last_ = fix;
    candidates_ = 0;
    ++counters_.reanchored;
    return FixVerdict::Reanchored;
  }
  ++counters_.jump;
  return FixVerdict::Jump;
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r' && c != '"' && c != ' ') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}
bool parse_num(const std::string& s, double& v) {
  if (s.empty()) return false;
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size();
}
}  // namespace

GpsCsvLog read_gps_csv(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("GPS CSV is empty");
  const auto header = split(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need : {"Gpstime", "Status", "Long", "Lat"})
    if (!col.count(need)) throw std::runtime_error(std::string("GPS CSV header lacks ") + need + ": " + line);
  const std::size_t it = col["Gpstime"], is = col["Status"], ilon = col["Long"], ilat = col["Lat"];
  const std::size_t need_cols = std::max(std::max(it, is), std::max(ilon, ilat)) + 1;
  GpsCsvLog log;
  std::size_t n = 1;
  auto bad = [&](const std::string& why) {
    ++log.bad_lines;
    if (log.errors.size() < 10) log.errors.push_back("line " + std::to_string(n) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    const auto f = split(line);
    if (f.size() < need_cols) {
      bad("expected " + std::to_string(need_cols) + " fields, got " + std::to_string(f.size()));
      continue;
    }
    GpsFix fix{};
    if (!parse_num(f[it], fix.t_s)) { bad("Gpstime '" + f[it] + "'"); continue; }
    // A void fix may carry empty or zero coordinates: keep it (as no-fix) so it is counted.
    if (f[is] == "A") fix.status = 0;
    else if (f[is] == "V") fix.status = kStatusNoFix;
    else { bad("Status '" + f[is] + "' is not A or V"); continue; }
    if (!parse_num(f[ilat], fix.position.lat_deg)) fix.position.lat_deg = std::nan("");
    if (!parse_num(f[ilon], fix.position.lon_deg)) fix.position.lon_deg = std::nan("");
    log.fixes.push_back(fix);
  }
  return log;
}

}  // namespace gps2vsl
