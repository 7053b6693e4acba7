// RxActivity: the receiver's frame rate and silence, checked against hand-counted frames and
// times (the caller's clock is simulated time; nothing here reads a clock).
#include <gtest/gtest.h>

#include "can_to_ros/core/rx_activity.h"

using can_to_ros::RxActivity;

TEST(RxActivity, RateIsFramesBetweenReportsOverTheirTime) {
  RxActivity a(1.0);
  EXPECT_FALSE(a.report(100.0).have_rate);  // nothing to measure over yet
  for (int i = 1; i <= 250; ++i) a.onFrame(100.0 + i * 0.004);  // 250 frames/s for 1 s
  auto r = a.report(101.0);
  ASSERT_TRUE(r.have_rate);
  EXPECT_DOUBLE_EQ(r.rate_hz, 250.0);
  EXPECT_NEAR(r.silent_s, 0.0, 1e-9);
  EXPECT_FALSE(r.timed_out);
  // 30 frames in the next 2 s: 15 Hz, whatever wall time those 2 s took
  for (int i = 1; i <= 30; ++i) a.onFrame(101.0 + i * 0.05);
  r = a.report(103.0);
  EXPECT_DOUBLE_EQ(r.rate_hz, 15.0);
  EXPECT_NEAR(r.silent_s, 0.5, 1e-9);  // the last frame at 102.5
}

TEST(RxActivity, SilenceLongerThanTheTimeoutTimesOut) {
  RxActivity a(1.0);
  a.report(10.0);
  a.onFrame(10.2);
  auto r = a.report(11.0);
  EXPECT_NEAR(r.silent_s, 0.8, 1e-9);
  EXPECT_FALSE(r.timed_out);
  r = a.report(11.3);
  EXPECT_NEAR(r.silent_s, 1.1, 1e-9);
  EXPECT_TRUE(r.timed_out);
  EXPECT_DOUBLE_EQ(r.rate_hz, 0.0);
  a.onFrame(11.4);
  EXPECT_FALSE(a.report(11.5).timed_out);
}

TEST(RxActivity, BeforeTheFirstFrameSilenceCountsFromTheFirstReport) {
  // On sim time the node starts at ROS time 0; the first report comes at the first /clock.
  RxActivity a(2.0);
  auto r = a.report(1.7e9);
  EXPECT_FALSE(r.any_frame);
  EXPECT_DOUBLE_EQ(r.silent_s, 0.0);
  r = a.report(1.7e9 + 2.5);
  EXPECT_FALSE(r.any_frame);
  EXPECT_DOUBLE_EQ(r.silent_s, 2.5);
  EXPECT_TRUE(r.timed_out);
}

TEST(RxActivity, TimeGoingBackStartsOver) {
  RxActivity a(1.0);
  a.report(50.0);
  for (int i = 1; i <= 10; ++i) a.onFrame(50.0 + i * 0.1);
  auto r = a.report(20.0);  // a replay started over
  EXPECT_FALSE(r.have_rate);
  EXPECT_DOUBLE_EQ(r.silent_s, 0.0);
  EXPECT_FALSE(r.timed_out);
  for (int i = 1; i <= 20; ++i) a.onFrame(20.0 + i * 0.05);
  r = a.report(21.0);
  ASSERT_TRUE(r.have_rate);
  EXPECT_DOUBLE_EQ(r.rate_hz, 20.0);
}

TEST(RxActivity, TwoReportsAtOneInstantMeasureFromTheFirst) {
  RxActivity a(1.0);
  a.report(0.0);
  for (int i = 1; i <= 10; ++i) a.onFrame(i * 0.1);
  EXPECT_DOUBLE_EQ(a.report(1.0).rate_hz, 10.0);
  EXPECT_FALSE(a.report(1.0).have_rate);  // zero time since: no rate, and no reset
  for (int i = 1; i <= 5; ++i) a.onFrame(1.0 + i * 0.1);
  EXPECT_DOUBLE_EQ(a.report(1.5).rate_hz, 10.0);
}
