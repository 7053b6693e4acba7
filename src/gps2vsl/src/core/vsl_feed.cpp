#include "gps2vsl/core/vsl_feed.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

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

enum class Kind : std::uint8_t { Ok, WrongType, NotInteger, OutOfRange };

// Digits only, no sign, no space, no leading zero (a "055" could be octal to someone).
bool plain_digits(const std::string& s, long long& out) {
  if (s.empty() || s.size() > 18 || (s.size() > 1 && s[0] == '0')) return false;
  out = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + (c - '0');
  }
  return true;
}

// A plain integer in the feed's own format: a JSON integer, or (allow_string) a string of
// decimal digits. A float (55.0), a hex or padded string is NotInteger; null, bool, a list or
// an object is WrongType.
Kind read_int(const json& v, bool allow_string, long long& out) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<long long>::max())) return Kind::NotInteger;
    out = static_cast<long long>(u);
    return Kind::Ok;
  }
  if (v.is_number_integer()) {
    out = v.get<long long>();
    return Kind::Ok;
  }
  if (v.is_number_float()) return Kind::NotInteger;
  if (v.is_string()) return allow_string && plain_digits(v.get_ref<const std::string&>(), out) ? Kind::Ok : Kind::NotInteger;
  return Kind::WrongType;
}

Kind read_id(const json& v, bool allow_string, int& id) {
  long long x = 0;
  const Kind k = read_int(v, allow_string, x);
  if (k != Kind::Ok) return k;
  if (x < 0 || x > std::numeric_limits<int>::max()) return Kind::NotInteger;
  id = static_cast<int>(x);
  return Kind::Ok;
}

// A short rendering of a raw field for a reason string.
std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 24) s = s.substr(0, 21) + "...";
  return s;
}

// What one row says about its gantry.
struct Row {
  Kind kind = Kind::Ok;
  int mph = 0;               // when kind is Ok
  double posted_at_s = 0.0;  // when kind is Ok
  std::string value;         // the limit as given, for a conflict's reason
  std::string why;           // when kind is not Ok
  bool same_as(const Row& o) const { return kind == o.kind && (kind == Kind::Ok ? mph == o.mph : why == o.why); }
};

void count(FeedParse& p, Kind k) {
  if (k == Kind::WrongType) ++p.rows_wrong_type;
  if (k == Kind::NotInteger) ++p.rows_not_integer;
  if (k == Kind::OutOfRange) ++p.rows_out_of_range;
}

Row limit_row(const json& raw_mph, bool allow_string, double posted_at_s, const LimitRule& rule) {
  Row r;
  r.value = shown(raw_mph);
  long long mph = 0;
  r.kind = read_int(raw_mph, allow_string, mph);
  if (r.kind == Kind::WrongType) {
    r.why = "limit " + r.value + " is not a number";
  } else if (r.kind == Kind::NotInteger) {
    r.why = "limit " + r.value + " is not a plain integer";
  } else if (std::string why = rule.check(static_cast<double>(mph)); !why.empty()) {
    r.kind = Kind::OutOfRange;
    r.why = std::move(why);
  } else {
    r.mph = static_cast<int>(mph);
    r.posted_at_s = posted_at_s;
  }
  return r;
}

Row bad_row(Kind k, std::string why) {
  Row r;
  r.kind = k;
  r.why = std::move(why);
  r.value = "invalid";
  return r;
}

// The rows of each gantry become its posting, its rejection or its conflict.
void settle(FeedParse& p, const std::map<int, std::vector<Row>>& by_id) {
  for (const auto& [id, rows] : by_id) {
    for (const Row& r : rows) count(p, r.kind);
    bool same = true;
    for (const Row& r : rows) same = same && r.same_as(rows.front());
    if (!same) {
      std::string values;
      for (const Row& r : rows) values += (values.empty() ? "" : ", ") + r.value;
      p.rows_conflicting += rows.size();
      p.conflicts[id] = values;
      p.rejected[id] = "conflicting rows: " + values;
      continue;
    }
    p.rows_duplicate += rows.size() - 1;
    const Row& r = rows.front();
    if (r.kind == Kind::Ok)
      p.postings[id] = Posting{r.mph, r.posted_at_s};
    else
      p.rejected[id] = r.why;
  }
}

}  // namespace

FeedParse parse_feed(std::string_view body, const FeedFormat& format, const LimitRule& rule) {
  FeedParse p;
  // The top level's members in order, duplicates included (a JSON object keeps only the last),
  // and whether an entry repeats one of its own fields ({"mph": 55, "mph": 70}).
  struct Member {
    std::string key;
    json value;
    std::string repeated_field;
  };
  std::vector<Member> members;
  std::string key, repeated;
  std::set<std::string> fields;
  bool top_object = false;
  const auto keep_members = [&](int depth, json::parse_event_t ev, json& parsed) {
    if (depth == 0 && ev == json::parse_event_t::object_start) top_object = true;
    if (!top_object) return true;
    if (depth == 2 && ev == json::parse_event_t::key) {
      const auto& f = parsed.get_ref<const std::string&>();
      if (!fields.insert(f).second && repeated.empty()) repeated = f;
    }
    if (depth != 1) return true;
    if (ev == json::parse_event_t::key) {
      key = parsed.get<std::string>();
      fields.clear();
      repeated.clear();
    } else if (ev == json::parse_event_t::value || ev == json::parse_event_t::object_end ||
               ev == json::parse_event_t::array_end) {
      members.push_back(Member{key, parsed, repeated});
    }
    return true;
  };
  json j;
  if (format.layout == FeedLayout::Project)
    j = json::parse(body.begin(), body.end(), keep_members, /*allow_exceptions=*/false);
  else
    j = json::parse(body.begin(), body.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    p.error = "malformed JSON";
    return p;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<int, std::vector<Row>> by_id;
  if (format.layout == FeedLayout::Deployed) {
    if (!j.is_array()) {
      p.error = "wrong layout: expected a JSON list of rows";
      return p;
    }
    for (const auto& row : j) {
      ++p.rows;
      if (!row.is_array() || row.size() <= std::max(format.id_field, format.mph_field)) {
        ++p.rows_wrong_type;
        continue;
      }
      int id = 0;
      if (const Kind k = read_id(row[format.id_field], true, id); k != Kind::Ok) {
        count(p, k);  // no gantry to attribute it to
        continue;
      }
      by_id[id].push_back(limit_row(row[format.mph_field], true, nan, rule));
    }
  } else {
    if (!j.is_object()) {
      p.error = "wrong layout: expected a JSON object of gantry id -> {mph, posted_at}";
      return p;
    }
    for (const auto& [name, entry, repeated_field] : members) {
      ++p.rows;
      int id = 0;
      if (const Kind k = read_id(json(name), true, id); k != Kind::Ok) {
        count(p, k);
        continue;
      }
      if (!repeated_field.empty()) {
        by_id[id].push_back(bad_row(Kind::WrongType, "entry repeats its field \"" + repeated_field + "\""));
        continue;
      }
      if (!entry.is_object() || !entry.contains("mph")) {
        by_id[id].push_back(bad_row(Kind::WrongType, "entry has no mph"));
        continue;
      }
      double posted = nan;
      if (entry.contains("posted_at")) {
        if (!entry["posted_at"].is_number()) {
          by_id[id].push_back(bad_row(Kind::WrongType, "posted_at is not a number"));
          continue;
        }
        posted = entry["posted_at"].get<double>();
      }
      by_id[id].push_back(limit_row(entry["mph"], /*allow_string=*/false, posted, rule));
    }
  }
  settle(p, by_id);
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
  counters_.rows_not_integer += o.parse.rows_not_integer;
  counters_.rows_out_of_range += o.parse.rows_out_of_range;
  counters_.rows_duplicate += o.parse.rows_duplicate;
  counters_.rows_conflicting += o.parse.rows_conflicting;
  rejected_ = o.parse.rejected;
  conflicts_ = o.parse.conflicts;
  for (const auto& c : o.parse.conflicts) good_.erase(c.first);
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
