#include "gps2vsl/core/vsl_feed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace gps2vsl;

namespace {
const FeedFormat kDeployed{FeedLayout::Deployed, 2, 9};
const FeedFormat kProject{FeedLayout::Project};
const LimitRule kRule{};
}  // namespace

TEST(LimitRule, MultiplesOfFiveWithin30And70) {
  for (int mph : {30, 35, 50, 65, 70}) EXPECT_EQ(kRule.check(mph), "") << mph;
  for (double mph : std::vector<double>{25.0, 75.0, 99.0, 52.0, 55.5, 0.0, -5.0, NAN, INFINITY}) EXPECT_NE(kRule.check(mph), "") << mph;
  LimitRule wide{20, 80, 10};
  EXPECT_EQ(wide.check(20), "");
  EXPECT_NE(wide.check(25), "");
  EXPECT_EQ(kRule.check(99), "limit 99 mph out of range [30, 70] step 5");
}

TEST(FeedParse, DeployedRowsWithIdInField2AndMphInField9) {
  const auto p = parse_feed(R"([[0,"I-24",41,"vsl",0,"","","","MPH",55],
                                [1,"I-24","42","vsl",0,"","","","MPH","60"],
                                [2,"I-24",43,"vsl",0,"","","","MPH",99],
                                [3,"I-24",44,"vsl",0,"","","","MPH",null],
                                [4,"I-24",null,"vsl",0,"","","","MPH",50],
                                [5,"short row"],
                                "not a row"])",
                            kDeployed, kRule);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.rows, 7u);
  ASSERT_EQ(p.postings.size(), 2u);
  EXPECT_EQ(p.postings.at(41).mph, 55);
  EXPECT_EQ(p.postings.at(42).mph, 60);  // decimal strings are the deployed feed's integers too
  EXPECT_TRUE(std::isnan(p.postings.at(41).posted_at_s));
  EXPECT_EQ(p.rows_out_of_range, 1u);
  EXPECT_EQ(p.rows_wrong_type, 4u);  // mph null, id null, short row, not a row
  EXPECT_EQ(p.rows_not_integer, 0u);
  EXPECT_EQ(p.rejected.at(43), "limit 99 mph out of range [30, 70] step 5");
  EXPECT_EQ(p.rejected.count(44), 1u);
}

TEST(FeedParse, DeployedIndicesAreConfigurable) {
  const auto p = parse_feed(R"([[55, 41]])", FeedFormat{FeedLayout::Deployed, 1, 0}, kRule);
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.postings.at(41).mph, 55);
}

TEST(FeedParse, ProjectLayout) {
  const auto p = parse_feed(R"({"41": {"mph": 45, "posted_at": 120.5}, "42": {"mph": 70},
                                "43": {"mph": "45"}, "x": {"mph": 50}, "44": {"mph": 47},
                                "45": {"mph": 50, "posted_at": "noon"}, "46": 50})",
                            kProject, kRule);
  ASSERT_TRUE(p.ok) << p.error;
  ASSERT_EQ(p.postings.size(), 2u);
  EXPECT_EQ(p.postings.at(41).mph, 45);
  EXPECT_DOUBLE_EQ(p.postings.at(41).posted_at_s, 120.5);
  EXPECT_TRUE(std::isnan(p.postings.at(42).posted_at_s));
  EXPECT_EQ(p.rows_wrong_type, 2u);   // 45 (posted_at "noon"), 46 (not an object)
  EXPECT_EQ(p.rows_not_integer, 2u);  // 43 (mph a string: the project layout's mph is a JSON integer), "x"
  EXPECT_EQ(p.rows_out_of_range, 1u);
  EXPECT_EQ(p.rejected.at(43), "limit \"45\" is not a plain integer");
  EXPECT_NE(p.rejected.at(44).find("out of range"), std::string::npos);
}

// Issue 11: "55.0", "0x37", " 55" all used to count as gantry 55.
TEST(FeedRules, IdsAndLimitsArePlainIntegersInTheDeployedLayout) {
  const auto p = parse_feed(R"([[0,0,"55.0",0,0,0,0,0,0,55],
                                [0,0,"0x37",0,0,0,0,0,0,55],
                                [0,0," 55",0,0,0,0,0,0,55],
                                [0,0,"55 ",0,0,0,0,0,0,55],
                                [0,0,"+55",0,0,0,0,0,0,55],
                                [0,0,"055",0,0,0,0,0,0,55],
                                [0,0,55.0,0,0,0,0,0,0,55],
                                [0,0,5.5e1,0,0,0,0,0,0,55],
                                [0,0,-55,0,0,0,0,0,0,55],
                                [0,0,"",0,0,0,0,0,0,55],
                                [0,0,41,0,0,0,0,0,0,"55.0"],
                                [0,0,42,0,0,0,0,0,0,"0x37"],
                                [0,0,43,0,0,0,0,0,0," 55"],
                                [0,0,44,0,0,0,0,0,0,55.0],
                                [0,0,45,0,0,0,0,0,0,"OFF"],
                                [0,0,46,0,0,0,0,0,0,"55"],
                                [0,0,"0",0,0,0,0,0,0,60]])",
                            kDeployed, kRule);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.rows, 17u);
  EXPECT_EQ(p.rows_not_integer, 15u);  // 10 ids, 5 limits
  EXPECT_EQ(p.rows_wrong_type, 0u);
  EXPECT_EQ(p.postings.count(55), 0u);
  ASSERT_EQ(p.postings.size(), 2u);
  EXPECT_EQ(p.postings.at(46).mph, 55);
  EXPECT_EQ(p.postings.at(0).mph, 60);
  EXPECT_EQ(p.rejected.at(41), "limit \"55.0\" is not a plain integer");
  EXPECT_EQ(p.rejected.at(42), "limit \"0x37\" is not a plain integer");
  EXPECT_EQ(p.rejected.at(43), "limit \" 55\" is not a plain integer");
  EXPECT_EQ(p.rejected.at(44), "limit 55.0 is not a plain integer");
  EXPECT_EQ(p.rejected.at(45), "limit \"OFF\" is not a plain integer");
}

TEST(FeedRules, IdsAndLimitsArePlainIntegersInTheProjectLayout) {
  const auto p = parse_feed(R"({"55.0": {"mph": 55}, "0x37": {"mph": 55}, " 55": {"mph": 55}, "055": {"mph": 55},
                                "-55": {"mph": 55}, "": {"mph": 55}, "99999999999": {"mph": 55},
                                "41": {"mph": 55.0}, "42": {"mph": "55"}, "43": {"mph": 5.5e1},
                                "44": {"mph": 55}})",
                            kProject, kRule);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.rows, 11u);
  EXPECT_EQ(p.rows_not_integer, 10u);
  EXPECT_EQ(p.postings.count(55), 0u);
  ASSERT_EQ(p.postings.size(), 1u);
  EXPECT_EQ(p.postings.at(44).mph, 55);
  EXPECT_EQ(p.rejected.at(41), "limit 55.0 is not a plain integer");
  EXPECT_EQ(p.rejected.at(42), "limit \"55\" is not a plain integer");
}

TEST(FeedRules, ConflictingRowsMakeTheGantryInvalidInTheDeployedLayout) {
  const auto p = parse_feed(R"([[0,0,55,0,0,0,0,0,0,55],
                                [1,0,55,0,0,0,0,0,0,70],
                                [2,0,56,0,0,0,0,0,0,60]])",
                            kDeployed, kRule);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.postings.count(55), 0u);
  EXPECT_EQ(p.postings.at(56).mph, 60);
  EXPECT_EQ(p.rows_conflicting, 2u);
  EXPECT_EQ(p.rows_duplicate, 0u);
  EXPECT_EQ(p.conflicts.at(55), "55, 70");
  EXPECT_EQ(p.rejected.at(55), "conflicting rows: 55, 70");
  // The same gantry spelled "55" and 55 is one gantry; a good row and a bad one conflict too.
  const auto q = parse_feed(R"([[0,0,"55",0,0,0,0,0,0,55], [0,0,55,0,0,0,0,0,0,99],
                                [0,0,57,0,0,0,0,0,0,50], [0,0,57,0,0,0,0,0,0,null]])",
                            kDeployed, kRule);
  EXPECT_EQ(q.postings.size(), 0u);
  EXPECT_EQ(q.rows_conflicting, 4u);
  EXPECT_EQ(q.rows_out_of_range, 1u);
  EXPECT_EQ(q.rows_wrong_type, 1u);
  EXPECT_EQ(q.rejected.at(55), "conflicting rows: 55, 99");
  EXPECT_EQ(q.rejected.at(57), "conflicting rows: 50, null");
}

TEST(FeedRules, IdenticalRepeatsAreCountedAndStayValid) {
  const auto p = parse_feed(R"([[0,0,55,0,0,0,0,0,0,55], [1,0,"55",0,9,0,0,0,0,"55"], [2,0,55,0,0,0,0,0,0,55],
                                [0,0,56,0,0,0,0,0,0,99], [0,0,56,0,0,0,0,0,0,99]])",
                            kDeployed, kRule);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.postings.at(55).mph, 55);
  EXPECT_EQ(p.rows_duplicate, 3u);
  EXPECT_EQ(p.rows_conflicting, 0u);
  EXPECT_TRUE(p.conflicts.empty());
  EXPECT_EQ(p.rows_out_of_range, 2u);  // both rows of 56 are bad rows, and stay rejected
  EXPECT_EQ(p.rejected.at(56), "limit 99 mph out of range [30, 70] step 5");
}

TEST(FeedRules, RepeatedKeysInTheProjectLayoutAreRowsToo) {
  // A JSON object keeps only its last member of a name; the feed said both.
  const auto p = parse_feed(R"({"55": {"mph": 55, "posted_at": 1}, "55": {"mph": 70}, "56": {"mph": 60},
                                "56": {"mph": 60, "posted_at": 2}, "57": {"mph": 55, "mph": 70}})",
                            kProject, kRule);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.rows, 5u);
  EXPECT_EQ(p.postings.count(55), 0u);
  EXPECT_EQ(p.rejected.at(55), "conflicting rows: 55, 70");
  EXPECT_EQ(p.rows_conflicting, 2u);
  EXPECT_EQ(p.postings.at(56).mph, 60);
  EXPECT_EQ(p.rows_duplicate, 1u);
  EXPECT_EQ(p.postings.count(57), 0u);
  EXPECT_EQ(p.rejected.at(57), "entry repeats its field \"mph\"");
  EXPECT_EQ(p.rows_wrong_type, 1u);
}

TEST(LimitTracker, AConflictInvalidatesTheGantryAtOnceAndSaysWhy) {
  VslLimitTracker tr(15.0);
  tr.on_fetch({0.0, true, "", parse_feed(R"([[0,0,55,0,0,0,0,0,0,55]])", kDeployed, kRule)});
  EXPECT_TRUE(tr.status(55, 1.0).valid);
  tr.on_fetch({5.0, true, "", parse_feed(R"([[0,0,55,0,0,0,0,0,0,55], [0,0,55,0,0,0,0,0,0,70]])", kDeployed, kRule)});
  const auto s = tr.status(55, 5.0);  // well within staleness of the earlier good 55
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.reason, "feed error: gantry 55 conflicting rows: 55, 70");
  EXPECT_EQ(tr.conflicts().at(55), "55, 70");
  EXPECT_EQ(tr.counters().rows_conflicting, 2u);
  tr.on_fetch({10.0, true, "", parse_feed(R"([[0,0,55,0,0,0,0,0,0,70]])", kDeployed, kRule)});
  EXPECT_TRUE(tr.status(55, 10.0).valid);
  EXPECT_EQ(tr.status(55, 10.0).mph, 70);
  EXPECT_TRUE(tr.conflicts().empty());
}

TEST(FeedParse, BadBodies) {
  for (const char* body : {"", "<html>\x01\xff not json {[", "[[0,1,41", "{\"41\": {\"mph\": 5", "nul"}) {
    const auto d = parse_feed(body, kDeployed, kRule);
    EXPECT_FALSE(d.ok) << body;
    EXPECT_EQ(d.error, "malformed JSON") << body;
  }
  EXPECT_EQ(parse_feed(R"({"41": {"mph": 55}})", kDeployed, kRule).error, "wrong layout: expected a JSON list of rows");
  EXPECT_NE(parse_feed(R"([[0,1,41]])", kProject, kRule).error.find("wrong layout"), std::string::npos);
  EXPECT_FALSE(parse_feed("55", kDeployed, kRule).ok);
  const auto empty = parse_feed("[]", kDeployed, kRule);
  EXPECT_TRUE(empty.ok);
  EXPECT_TRUE(empty.postings.empty());
  EXPECT_THROW(parse_layout("xml"), std::invalid_argument);
  EXPECT_EQ(parse_layout("project"), FeedLayout::Project);
}

TEST(LimitTracker, KeepsLastGoodUntilStaleThenSaysWhy) {
  VslLimitTracker tr(15.0);
  EXPECT_EQ(tr.status(41, 0).reason, "no feed response yet");
  tr.on_fetch({100.0, true, "", parse_feed(R"([[0,0,41,0,0,0,0,0,0,55]])", kDeployed, kRule)});
  auto s = tr.status(41, 100.0);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.mph, 55);
  EXPECT_DOUBLE_EQ(s.age_s, 0.0);
  tr.on_fetch({105.0, false, "connection refused", {}});
  s = tr.status(41, 115.0);
  EXPECT_TRUE(s.valid);  // 15 s old: still within the limit
  EXPECT_DOUBLE_EQ(s.age_s, 15.0);
  s = tr.status(41, 115.1);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.reason, "feed stale: connection refused");
  EXPECT_EQ(s.mph, 55);
  // A gantry never seen, with the feed failing:
  EXPECT_EQ(tr.status(42, 115.0).reason, "feed error: connection refused");
  // Recovery.
  tr.on_fetch({120.0, true, "", parse_feed(R"([[0,0,41,0,0,0,0,0,0,60]])", kDeployed, kRule)});
  s = tr.status(41, 120.5);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.mph, 60);
  EXPECT_EQ(tr.status(42, 120.5).reason, "feed error: gantry 42 not in feed");
  EXPECT_EQ(tr.counters().fetches, 3u);
  EXPECT_EQ(tr.counters().fetch_errors, 1u);
}

TEST(LimitTracker, OutOfRangeIsRejectedKeepingTheLastGood) {
  VslLimitTracker tr(10.0);
  tr.on_fetch({0.0, true, "", parse_feed(R"({"41": {"mph": 50}})", kProject, kRule)});
  tr.on_fetch({5.0, true, "", parse_feed(R"({"41": {"mph": 99}})", kProject, kRule)});
  auto s = tr.status(41, 9.0);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.mph, 50);
  s = tr.status(41, 10.5);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.reason, "feed stale: gantry 41 limit 99 mph out of range [30, 70] step 5");
  EXPECT_EQ(tr.counters().rows_out_of_range, 1u);
}

TEST(LimitTracker, MalformedBodyCountsAsAFetchError) {
  VslLimitTracker tr(10.0);
  tr.on_fetch({0.0, true, "", parse_feed("<html>", kDeployed, kRule)});
  EXPECT_EQ(tr.status(41, 0.0).reason, "feed error: malformed JSON");
  EXPECT_EQ(tr.counters().fetch_errors, 1u);
}
