#include "gps2vsl/core/vsl_feed.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gps2vsl {

using nlohmann::json;

FeedLayout parse_layout(const std::string& name) {
  if (name == "deployed") return FeedLayout::Deployed;
  if (name == "project") return FeedLayout::Project;
  throw std::invalid_argument("feed layout must be 'deployed' or 'project', not '" + name + "'");
}

const char* to_string(FeedLayout layout) { return layout == FeedLayout::Project ? "project" : "deployed"; }

std::string LimitRule::check(double mph) const {
  std::ostringstream why;
  if (!std::isfinite(mph) || mph < min_mph || mph > max_mph || std::fmod(mph, 1.0) != 0.0 ||
      (step_mph > 0 && static_cast<long long>(mph) % step_mph != 0)) {
    why << "limit " << mph << " mph out of range [" << min_mph << ", " << max_mph << "] step " << step_mph;
    return why.str();
  }
  return {};
}

namespace {

// An integer from a JSON number or a decimal string ("55"); the deployed feed's fields may be
// either. Anything else (null, bool, "OFF", 55.5 for an id) is a wrong type.
bool as_number(const json& v, double& out) {
  if (v.is_number()) {
    out = v.get<double>();
    return std::isfinite(out);
  }
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    if (s.empty()) return false;
    std::size_t used = 0;
    try {
      out = std::stod(s, &used);
    } catch (const std::exception&) {
      return false;
    }
    return used == s.size() && std::isfinite(out);
  }
  return false;
}

bool as_id(const json& v, int& out) {
  double d;
  if (!as_number(v, d) || std::fmod(d, 1.0) != 0.0 || d < 0 || d > std::numeric_limits<int>::max()) return false;
  out = static_cast<int>(d);
  return true;
}

void take(FeedParse& p, int id, double mph, double posted_at_s, const LimitRule& rule) {
  const auto why = rule.check(mph);
  if (!why.empty()) {
    ++p.rows_out_of_range;
    p.rejected[id] = why;
    return;
  }
  p.postings[id] = Posting{static_cast<int>(mph), posted_at_s};
}

}  // namespace

FeedParse parse_feed(std::string_view body, const FeedFormat& format, const LimitRule& rule) {
  FeedParse p;
  const json j = json::parse(body.begin(), body.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    p.error = "malformed JSON";
    return p;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (format.layout == FeedLayout::Deployed) {
    if (!j.is_array()) {
      p.error = "wrong layout: expected a JSON list of rows";
      return p;
    }
    for (const auto& row : j) {
      ++p.rows;
      int id;
      double mph;
      if (!row.is_array() || row.size() <= std::max(format.id_field, format.mph_field) ||
          !as_id(row[format.id_field], id)) {
        ++p.rows_wrong_type;
        continue;
      }
      if (!as_number(row[format.mph_field], mph)) {
        ++p.rows_wrong_type;
        p.rejected[id] = "limit field " + std::to_string(format.mph_field) + " is not a number";
        continue;
      }
      take(p, id, mph, nan, rule);
    }
  } else {
    if (!j.is_object()) {
      p.error = "wrong layout: expected a JSON object of gantry id -> {mph, posted_at}";
      return p;
    }
    for (const auto& [key, entry] : j.items()) {
      ++p.rows;
      int id;
      if (!as_id(json(key), id)) {
        ++p.rows_wrong_type;
        continue;
      }
      double mph, posted = nan;
      if (!entry.is_object() || !entry.contains("mph") || !entry["mph"].is_number() ||
          !as_number(entry["mph"], mph)) {
        ++p.rows_wrong_type;
        p.rejected[id] = "entry has no numeric mph";
        continue;
      }
      if (entry.contains("posted_at")) {
        if (!entry["posted_at"].is_number()) {
          ++p.rows_wrong_type;
          p.rejected[id] = "posted_at is not a number";
          continue;
        }
        posted = entry["posted_at"].get<double>();
      }
      take(p, id, mph, posted, rule);
    }
  }
  p.ok = true;
  return p;
}

void VslLimitTracker::on_fetch(const FetchOutcome& o) {
  has_fetched_ = true;
  ++counters_.fetches;
  last_ok_ = o.ok && o.parse.ok;
  if (!last_ok_) {
    ++counters_.fetch_errors;
    last_error_ = !o.error.empty() ? o.error : o.parse.error;
    return;
  }
  last_error_.clear();
  has_readable_ = true;
  counters_.rows_wrong_type += o.parse.rows_wrong_type;
  counters_.rows_out_of_range += o.parse.rows_out_of_range;
  rejected_ = o.parse.rejected;
  present_.clear();
  for (const auto& [id, posting] : o.parse.postings) {
    good_[id] = Good{posting.mph, o.t_s};
    present_[id] = true;
  }
}

LimitStatus VslLimitTracker::status(int gantry_id, double now_s) const {
  LimitStatus s;
  s.age_s = std::numeric_limits<double>::quiet_NaN();
  const auto g = good_.find(gantry_id);
  if (g != good_.end()) {
    s.mph = g->second.mph;
    s.age_s = now_s - g->second.t_s;
    if (s.age_s >= 0.0 && s.age_s <= staleness_s_) {
      s.valid = true;
      return s;
    }
  }
  // Invalid: say the most specific reason.
  const bool had = g != good_.end();
  const std::string prefix = had ? "feed stale: " : "feed error: ";
  if (!has_fetched_) {
    s.reason = "no feed response yet";
  } else if (!last_ok_) {
    s.reason = prefix + last_error_;
  } else if (const auto r = rejected_.find(gantry_id); r != rejected_.end()) {
    s.reason = prefix + "gantry " + std::to_string(gantry_id) + " " + r->second;
  } else if (!present_.count(gantry_id)) {
    s.reason = prefix + "gantry " + std::to_string(gantry_id) + " not in feed";
  } else if (had && s.age_s < 0.0) {
    s.reason = "feed stale: clock went backwards";
  } else {
    std::ostringstream why;  // present in the latest feed, but no response since
    why.precision(3);
    why << "feed stale: no response for " << s.age_s << " s";
    s.reason = why.str();
  }
  return s;
}

}  // namespace gps2vsl
