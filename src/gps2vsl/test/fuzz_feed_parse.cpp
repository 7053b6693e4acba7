// libFuzzer: parse_feed never crashes or throws on any body, in either layout, and what it
// accepts obeys the feed rules (README "Feed rules"), checked here from outside the parser.
#include "gps2vsl/core/vsl_feed.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();  // libFuzzer reports it as a crash with the input
}

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Whether n is written somewhere in the body as a plain integer token: "n" in quotes, or n
// bare between JSON punctuation/space. An id or limit taken from "0x37", " 55", 55.0 or 5.5e1
// has no such spelling unless the same number is also written plainly elsewhere.
bool written_plainly(std::string_view body, long long n) {
  const std::string digits = std::to_string(n);
  for (std::size_t at = body.find(digits); at != std::string_view::npos; at = body.find(digits, at + 1)) {
    const char before = at == 0 ? ' ' : body[at - 1];
    const std::size_t end = at + digits.size();
    const char after = end >= body.size() ? ' ' : body[end];
    if (before == '"' && after == '"') return true;
    const bool open = before == '[' || before == ',' || before == ':' || space(before);
    const bool close = after == ']' || after == ',' || after == '}' || space(after);
    if (open && close) return true;
  }
  return false;
}

void check(std::string_view body, const gps2vsl::FeedParse& p, const gps2vsl::LimitRule& rule) {
  if (!p.ok) {
    require(!p.error.empty() && p.postings.empty());
    return;
  }
  // Every row lands in at most one of the bad-row counters; duplicates and conflicts are rows too.
  require(p.rows_wrong_type + p.rows_not_integer + p.rows_out_of_range <= p.rows);
  require(p.rows_duplicate + p.rows_conflicting <= p.rows);
  require(p.postings.size() + p.rejected.size() <= p.rows);
  for (const auto& [id, posting] : p.postings) {
    require(id >= 0);
    require(rule.check(posting.mph).empty());
    require(written_plainly(body, id));
    require(written_plainly(body, posting.mph));
    require(p.rejected.count(id) == 0 && p.conflicts.count(id) == 0);
  }
  for (const auto& [id, values] : p.conflicts) {
    require(p.rejected.count(id) == 1 && p.rejected.at(id) == "conflicting rows: " + values);
  }
  if (!p.conflicts.empty()) require(p.rows_conflicting >= 2 * p.conflicts.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view body(reinterpret_cast<const char*>(data), size);
  const gps2vsl::LimitRule rule{};
  check(body, gps2vsl::parse_feed(body, {gps2vsl::FeedLayout::Deployed, 2, 9}, rule), rule);
  check(body, gps2vsl::parse_feed(body, {gps2vsl::FeedLayout::Project}, rule), rule);
  // Small field indices reach the id/limit rules with short rows, which random bodies make more often.
  check(body, gps2vsl::parse_feed(body, {gps2vsl::FeedLayout::Deployed, 0, 1}, rule), rule);
  return 0;
}
