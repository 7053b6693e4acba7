// The VSL feed: parsing both layouts, validating posted limits, and keeping the last good
// limit per gantry until it is stale.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace gps2vsl {

enum class FeedLayout : std::uint8_t {
  Deployed,  // JSON list of rows (lists); gantry id in field id_field, mph in field mph_field
  Project,   // JSON object: "<gantry id>" -> {"mph": int, "posted_at": seconds}
};
// "deployed" or "project"; throws std::invalid_argument otherwise.
FeedLayout parse_layout(const std::string& name);
const char* to_string(FeedLayout layout);  // the name parse_layout reads

struct FeedFormat {
  FeedLayout layout = FeedLayout::Deployed;
  std::size_t id_field = 2;   // 0-based, as the deployed feed
  std::size_t mph_field = 9;
};

struct LimitRule {
  int min_mph = 30;
  int max_mph = 70;
  int step_mph = 5;
  // Empty when mph is a valid posted limit, else why not.
  std::string check(double mph) const;
};

struct Posting {
  int mph;
  double posted_at_s;  // the feed's own time of posting (server clock), NaN when not given
};

// Feed rules (README "Feed rules"):
//  - A gantry id and a posted limit are plain integers in the layout's own format: deployed, a
//    JSON integer or a string of decimal digits ("55"); project, the key a string of decimal
//    digits and "mph" a JSON integer. "55.0", 55.0, "0x37", " 55", "+55", "055", "5e1" are not
//    plain integers: the row is rejected and counted (rows_not_integer), never read as 55.
//  - Rows for one gantry that disagree (55 and 70 mph, or a good row and a bad one) make that
//    gantry's limit invalid with the reason, counted in rows_conflicting (every row of it).
//  - Identical repeats (the same limit again) are counted in rows_duplicate and stay valid: the
//    feed says the same thing twice, nothing is in doubt.
struct FeedParse {
  bool ok = false;                       // the body as a whole was readable
  std::string error;                     // why not, when !ok
  std::map<int, Posting> postings;       // valid limits by gantry id
  std::map<int, std::string> rejected;   // gantry id -> why its row(s) were rejected
  std::map<int, std::string> conflicts;  // gantry id -> its disagreeing values (also in rejected)
  std::size_t rows = 0;                  // rows/entries seen
  std::size_t rows_wrong_type = 0;       // not a row, too short, or a field null/bool/list/object
  std::size_t rows_not_integer = 0;      // id or limit a string/number that is not a plain integer
  std::size_t rows_out_of_range = 0;     // mph fails the LimitRule
  std::size_t rows_duplicate = 0;        // repeats of an identical row (not counting the first)
  std::size_t rows_conflicting = 0;      // rows of gantries whose rows disagree
};

// Never throws: any malformed body becomes ok = false with the reason.
FeedParse parse_feed(std::string_view body, const FeedFormat& format, const LimitRule& rule);

// What a fetch gave, stamped on the node's clock when it was taken in.
struct FetchOutcome {
  double t_s;
  bool ok;            // transport and body fine (parse.ok)
  std::string error;  // transport or parse error when !ok
  FeedParse parse;
};

struct LimitStatus {
  bool valid = false;
  int mph = 0;          // last good value (also when stale), 0 when none
  double age_s;         // now - time of the fetch that gave it, NaN when none
  std::string reason;   // empty when valid
};

struct FeedCounters {
  std::uint64_t fetches = 0, fetch_errors = 0, rows_wrong_type = 0, rows_not_integer = 0, rows_out_of_range = 0,
                rows_duplicate = 0, rows_conflicting = 0;
};

// The last good limit of each gantry, kept until it is older than staleness_s. A gantry whose
// rows conflict in a feed loses its last good limit at once: the feed contradicts itself about
// now, so no earlier value can be trusted either.
class VslLimitTracker {
 public:
  explicit VslLimitTracker(double staleness_s = 15.0) : staleness_s_(staleness_s) {}
  void on_fetch(const FetchOutcome& outcome);
  LimitStatus status(int gantry_id, double now_s) const;
  const FeedCounters& counters() const { return counters_; }
  const std::string& last_error() const { return last_error_; }
  double staleness_s() const { return staleness_s_; }
  bool has_fetched() const { return has_fetched_; }
  // Gantries whose rows disagreed in the latest readable feed, with their values.
  const std::map<int, std::string>& conflicts() const { return conflicts_; }

 private:
  struct Good {
    int mph;
    double t_s;
  };
  double staleness_s_;
  std::map<int, Good> good_;
  std::map<int, std::string> rejected_;  // by the latest readable feed
  std::map<int, std::string> conflicts_;  // by the latest readable feed
  std::map<int, bool> present_;          // in the latest readable feed
  bool has_fetched_ = false, last_ok_ = false, has_readable_ = false;
  std::string last_error_;
  FeedCounters counters_;
};

}  // namespace gps2vsl
