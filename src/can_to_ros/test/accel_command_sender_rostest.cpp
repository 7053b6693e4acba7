// AccelCommandSenderNodelet over ROS: topic sink at 30 Hz, engage hold, clamping, read-only,
// diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <rosgraph_msgs/Clock.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <atomic>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "can_to_ros/AccelCommand.h"
#include "can_to_ros/CanFrame.h"
#include "can_to_ros/CruiseState.h"

namespace {

struct Recorder {
  std::mutex m;
  std::vector<can_to_ros::CanFrame> frames;
  void cb(const can_to_ros::CanFrame::ConstPtr& f) {
    std::lock_guard<std::mutex> l(m);
    frames.push_back(*f);
  }
};

int16_t raw(const can_to_ros::CanFrame& f) { return static_cast<int16_t>((f.data[0] << 8) | f.data[1]); }

}  // namespace

TEST(AccelCommandSender, TopicSinkRateHoldClampAndReadOnly) {
  ros::NodeHandle nh;
  // Under use_sim_time (accel_command_sender_simtime.test) this test is the clock: simulated
  // time starts at 1000 s and runs at wall speed; the sender's timer and stamps must follow it.
  const bool sim = ros::Time::isSimTime();
  std::atomic<bool> clock_running{true};
  std::thread clock_thread;
  if (sim) {
    ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    clock_thread = std::thread([clock_pub, &clock_running]() mutable {
      const ros::WallTime w0 = ros::WallTime::now();
      while (clock_running) {
        rosgraph_msgs::Clock c;
        c.clock = ros::Time(1000.0 + (ros::WallTime::now() - w0).toSec());
        clock_pub.publish(c);
        ros::WallDuration(0.001).sleep();
      }
    });
  }
  Recorder live, ro;
  std::map<std::string, std::string> diag;
  std::mutex diag_m;
  auto s1 = nh.subscribe<can_to_ros::CanFrame>("live/car/can/tx", 1000, &Recorder::cb, &live);
  auto s2 = nh.subscribe<can_to_ros::CanFrame>("ro/car/can/tx", 1000, &Recorder::cb, &ro);
  auto s3 = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& a) {
        std::lock_guard<std::mutex> l(diag_m);
        for (const auto& st : a->status) {
          if (st.name.find("live") == std::string::npos) continue;
          for (const auto& kv : st.values) diag[kv.key] = kv.value;
        }
      });
  std::vector<ros::Publisher> cruise = {nh.advertise<can_to_ros::CruiseState>("live/car/cruise", 10),
                                        nh.advertise<can_to_ros::CruiseState>("ro/car/cruise", 10)};
  std::vector<ros::Publisher> cmd = {nh.advertise<can_to_ros::AccelCommand>("live/car/cruise/accel_cmd", 10),
                                     nh.advertise<can_to_ros::AccelCommand>("ro/car/cruise/accel_cmd", 10)};
  ros::AsyncSpinner spinner(2);
  spinner.start();
  // Wait until the nodes are up and connected.
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(20);
  while (ros::WallTime::now() < give_up &&
         (s1.getNumPublishers() == 0 || s2.getNumPublishers() == 0 ||
          cmd[0].getNumSubscribers() == 0 || cruise[1].getNumSubscribers() == 0)) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(s1.getNumPublishers(), 0u);
  { std::lock_guard<std::mutex> l(live.m); live.frames.clear(); }

  // 3 s of a 30 Hz controller asking for 5 m/s^2 with cruise engaged from the start.
  const ros::WallTime t0 = ros::WallTime::now();
  ros::Rate r(30);
  while (ros::WallTime::now() - t0 < ros::WallDuration(3.0)) {
    can_to_ros::CruiseState c;
    c.header.stamp = ros::Time::now();
    c.engaged = c.controls_allowed = true;
    c.cruise_state = 8;
    can_to_ros::AccelCommand a;
    a.header.stamp = ros::Time::now();
    a.accel_mps2 = 5.0;
    for (auto& p : cruise) p.publish(c);
    for (auto& p : cmd) p.publish(a);
    r.sleep();
  }
  ros::WallDuration(0.3).sleep();
  std::lock_guard<std::mutex> l(live.m);
  ASSERT_FALSE(live.frames.empty());
  if (sim) {  // frames stamped with simulated time, not the wall clock
    EXPECT_GT(live.frames.front().header.stamp.toSec(), 1000.0);
    EXPECT_LT(live.frames.back().header.stamp.toSec(), 1100.0);
  } else {
    EXPECT_GT(live.frames.front().header.stamp.toSec(), 1e9);
  }
  const size_t n = live.frames.size();
  EXPECT_GE(n, 80u);  // 30 Hz over ~3.3 s
  EXPECT_LE(n, 110u);
  int hold = 0, clamped = 0;
  for (const auto& f : live.frames) {
    ASSERT_EQ(f.id, 0x343u);
    ASSERT_EQ(f.data.size(), 8u);
    unsigned sum = 8 + 0x43 + 0x03;
    for (int i = 0; i < 7; ++i) sum += f.data[i];
    EXPECT_EQ(sum & 0xFF, f.data[7]);
    if (raw(f) == 0 && (f.data[3] & 0x40)) ++hold;  // in control, holding zero
    if (raw(f) == 2000) ++clamped;
  }
  EXPECT_GE(hold, 25);  // the first second after engagement
  EXPECT_LE(hold, 35);
  EXPECT_GE(clamped, 40);  // 5.0 clamped to +2.0 afterwards
  // 0.3 s after the controller stopped: its last command is stale, the frame is neutral.
  EXPECT_EQ(raw(live.frames.back()), 0);
  EXPECT_EQ(live.frames.back().data[3] & 0x40, 0);
  {
    std::lock_guard<std::mutex> l2(ro.m);
    EXPECT_TRUE(ro.frames.empty()) << "read-only sender transmitted " << ro.frames.size();
  }
  std::lock_guard<std::mutex> l3(diag_m);
  ASSERT_TRUE(diag.count("ticks_active")) << "no diagnostics from the live sender";
  EXPECT_GT(std::stoi(diag["ticks_active"]), 0);
  EXPECT_GT(std::stoi(diag["clamped"]), 0);
  EXPECT_EQ(diag["frames_refused_by_allow_list"], "0");
  clock_running = false;
  if (clock_thread.joinable()) clock_thread.join();
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "accel_command_sender_rostest");
  return RUN_ALL_TESTS();
}
