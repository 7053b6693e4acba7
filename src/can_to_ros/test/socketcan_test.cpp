// SocketCanSource / SocketCanSink on a real vcan interface.
//
// Needs a kernel with AF_CAN and a vcan interface named by MW_SOCKETCAN_IFACE (default vcan0),
// and root for the down/up test. This machine's kernel has neither: here the tests skip with
// the reason, and the qemu integration test (qemu_socketcan_integration) runs this binary
// inside a Debian kernel with MW_REQUIRE_SOCKETCAN=1, where a missing interface is a failure.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>

#include "can_to_ros/core/socketcan.h"
#include "can_to_ros/core/socketcan_source.h"

using namespace can_to_ros;

namespace {

std::string testIface() {
  const char* e = std::getenv("MW_SOCKETCAN_IFACE");
  return e ? e : "vcan0";
}
// A second interface for the multi-bus test.
std::string testIface2() {
  const char* e = std::getenv("MW_SOCKETCAN_IFACE2");
  return e ? e : "vcan1";
}

double realtimeNow() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Why SocketCAN is not usable here, or "" when it is.
std::string unavailableReason() {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return "this kernel has no AF_CAN (" + std::string(std::strerror(errno)) + ")";
  close(fd);
  if (if_nametoindex(testIface().c_str()) == 0) return "no interface " + testIface();
  return "";
}

#define REQUIRE_SOCKETCAN()                                                            \
  do {                                                                                 \
    const std::string why = unavailableReason();                                       \
    if (!why.empty()) {                                                                \
      if (std::getenv("MW_REQUIRE_SOCKETCAN")) FAIL() << "SocketCAN required: " << why; \
      GTEST_SKIP() << why << "; runs in the qemu integration test";                    \
    }                                                                                  \
  } while (0)

// Writes a raw can_frame with any id bits (error frames included), bypassing our sink.
void rawSend(uint32_t can_id, std::initializer_list<uint8_t> bytes, const std::string& dev = testIface()) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(dev.c_str()));
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  can_frame cf{};
  cf.can_id = can_id;
  cf.can_dlc = static_cast<uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), cf.data);
  ASSERT_EQ(write(fd, &cf, sizeof(cf)), static_cast<ssize_t>(sizeof(cf)));
  close(fd);
}

// Reads until a frame arrives (skipping none) or timeout.
bool readOne(SocketCanSource* src, Frame* f, double timeout_s = 1.0) {
  return src->read(f, timeout_s) == ReadStatus::kFrame;
}

SocketCanOptions opts() {
  SocketCanOptions o;
  o.iface = testIface();
  o.reconnect_min_s = 0.05;
  o.reconnect_max_s = 0.2;
  return o;
}

}  // namespace

TEST(SocketCan, ParseIdList) {
  std::vector<uint32_t> ids;
  std::string err;
  ASSERT_TRUE(parseCanIdList("0x343, 180,0x1D2", &ids, &err));
  EXPECT_EQ(ids, (std::vector<uint32_t>{0x343, 180, 0x1D2}));
  EXPECT_FALSE(parseCanIdList("0x343,zz", &ids, &err));
  EXPECT_NE(err.find("zz"), std::string::npos);
}

TEST(SocketCan, MissingInterfaceIsAClearErrorAndKeepsRetrying) {
  SocketCanOptions o = opts();
  o.iface = "mwnosuch0";
  SocketCanSource src(o);
  Frame f;
  EXPECT_EQ(src.read(&f, 0.3), ReadStatus::kTimeout);
  EXPECT_FALSE(src.connected());
  EXPECT_GE(src.counters().open_failures, 2u);  // retried within 0.3 s at 0.05..0.2 s back-off
  EXPECT_NE(src.status().find("mwnosuch0"), std::string::npos) << src.status();
  const bool has_reason = src.status().find("no such interface") != std::string::npos ||
                          src.status().find("no SocketCAN") != std::string::npos;
  EXPECT_TRUE(has_reason) << src.status();
}

TEST(SocketCan, SinkToSourceWithKernelStamp) {
  REQUIRE_SOCKETCAN();
  SocketCanSource src(opts());
  Frame f;
  EXPECT_EQ(src.read(&f, 0.05), ReadStatus::kTimeout);  // opens; nothing on the bus yet
  ASSERT_TRUE(src.connected()) << src.status();
  SocketCanSink sink(opts());
  Frame out;
  out.id = 0x1D2;
  out.dlc = 8;
  for (int i = 0; i < 8; ++i) out.data[i] = static_cast<uint8_t>(0x10 + i);
  const double before = realtimeNow();
  ASSERT_TRUE(sink.send(out)) << sink.status();
  ASSERT_TRUE(readOne(&src, &f));
  const double after = realtimeNow();
  EXPECT_EQ(f.id, 0x1D2u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_FALSE(f.is_extended);
  EXPECT_FALSE(f.is_error);
  EXPECT_EQ(f.data[7], 0x17);
  EXPECT_GE(f.stamp_s, before - 1e-3);
  EXPECT_LE(f.stamp_s, after);
  EXPECT_EQ(src.counters().unstamped, 0u);  // the stamp came from the kernel
  EXPECT_EQ(sink.counters().sent, 1u);
}

TEST(SocketCan, KernelStampIsReceiveTimeNotReadTime) {
  REQUIRE_SOCKETCAN();
  SocketCanSource src(opts());
  Frame f;
  src.read(&f, 0.05);
  ASSERT_TRUE(src.connected()) << src.status();
  const double sent_at = realtimeNow();
  rawSend(0x0B4, {1, 2, 3, 4, 5, 6, 7, 8});
  usleep(300 * 1000);  // the node "gets round to it" 0.3 s later
  ASSERT_TRUE(readOne(&src, &f));
  EXPECT_NEAR(f.stamp_s, sent_at, 0.1);
}

TEST(SocketCan, KernelIdFilter) {
  REQUIRE_SOCKETCAN();
  SocketCanOptions o = opts();
  o.id_filter = {0x343, 0x18DAF110};
  SocketCanSource src(o);
  Frame f;
  src.read(&f, 0.05);
  ASSERT_TRUE(src.connected()) << src.status();
  rawSend(0x123, {1});
  rawSend(0x343, {2});
  rawSend(0x18DAF110 | CAN_EFF_FLAG, {3});
  ASSERT_TRUE(readOne(&src, &f));
  EXPECT_EQ(f.id, 0x343u);
  ASSERT_TRUE(readOne(&src, &f));
  EXPECT_EQ(f.id, 0x18DAF110u);
  EXPECT_TRUE(f.is_extended);
  EXPECT_EQ(src.read(&f, 0.1), ReadStatus::kTimeout);  // 0x123 never woke us
  EXPECT_EQ(src.counters().frames, 2u);
}

TEST(SocketCan, ErrorFramesAreReturnedAndCounted) {
  REQUIRE_SOCKETCAN();
  SocketCanSource src(opts());
  Frame f;
  src.read(&f, 0.05);
  ASSERT_TRUE(src.connected()) << src.status();
  rawSend(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0});
  rawSend(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_PASSIVE, 0, 0, 0, 0, 0, 0});
  rawSend(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {0, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(readOne(&src, &f));
  EXPECT_TRUE(f.is_error);
  EXPECT_EQ(f.id, static_cast<uint32_t>(CAN_ERR_BUSOFF));
  ASSERT_TRUE(readOne(&src, &f));
  ASSERT_TRUE(readOne(&src, &f));
  EXPECT_EQ(src.counters().error_frames, 3u);
  EXPECT_EQ(src.counters().bus_off, 1u);
  EXPECT_EQ(src.counters().controller_errors, 1u);
  EXPECT_EQ(src.counters().restarted, 1u);
  EXPECT_EQ(src.counters().frames, 0u);
}

TEST(SocketCan, InterfaceDownAndUpIsSurvived) {
  REQUIRE_SOCKETCAN();
  if (geteuid() != 0) GTEST_SKIP() << "needs root to set the interface down";
  const std::string dev = testIface();
  SocketCanSource src(opts());
  SocketCanSink sink(opts());
  Frame f;
  src.read(&f, 0.05);
  ASSERT_TRUE(src.connected()) << src.status();
  ASSERT_EQ(std::system(("ip link set " + dev + " down").c_str()), 0);
  EXPECT_EQ(src.read(&f, 0.3), ReadStatus::kTimeout);
  EXPECT_FALSE(src.connected());
  EXPECT_GE(src.counters().disconnects, 1u);
  EXPECT_NE(src.status().find("down"), std::string::npos) << src.status();
  Frame out;
  out.id = 0x343;
  out.dlc = 8;
  EXPECT_FALSE(sink.send(out));  // not on the bus, counted, no exception, no block
  EXPECT_GE(sink.counters().other_errors + sink.counters().not_connected, 1u);
  ASSERT_EQ(std::system(("ip link set " + dev + " up").c_str()), 0);
  // Back-off is at most 0.2 s here; within a second both ends are back.
  bool got = false;
  for (int i = 0; i < 20 && !got; ++i) {
    src.read(&f, 0.05);
    if (src.connected() && sink.send(out)) got = readOne(&src, &f, 0.5);
  }
  ASSERT_TRUE(got) << src.status() << " / " << sink.status();
  EXPECT_EQ(f.id, 0x343u);
  EXPECT_GE(src.counters().opens, 2u);
  EXPECT_NE(src.status().find("receiving"), std::string::npos);
}

TEST(SocketCan, SinkCountsEnobufsAndKeepsGoing) {
  REQUIRE_SOCKETCAN();
  if (geteuid() != 0) GTEST_SKIP() << "needs root for tc";
  const std::string dev = testIface();
  // A token-bucket qdisc far slower than we send: the kernel drops what does not fit and
  // write() reports ENOBUFS, as a full controller queue on the car does.
  if (std::system(("tc qdisc add dev " + dev + " root tbf rate 8kbit burst 64 limit 64 2>/dev/null").c_str()) != 0) {
    if (std::getenv("MW_REQUIRE_SOCKETCAN")) FAIL() << "cannot add a tbf qdisc to " << dev;
    GTEST_SKIP() << "no tc / sch_tbf";
  }
  SocketCanSink sink(opts());
  Frame out;
  out.id = 0x343;
  out.dlc = 8;
  int ok = 0;
  for (int i = 0; i < 200; ++i) ok += sink.send(out) ? 1 : 0;
  const SocketCanTxCounters c = sink.counters();
  std::system(("tc qdisc del dev " + dev + " root").c_str());
  EXPECT_GT(c.enobufs, 0u);
  EXPECT_GT(ok, 0);
  EXPECT_EQ(c.sent + c.enobufs, 200u);
  EXPECT_EQ(c.other_errors, 0u);
  EXPECT_TRUE(sink.connected());  // a full queue is not a reason to reconnect
  EXPECT_NE(sink.status().find("ENOBUFS"), std::string::npos) << sink.status();
  usleep(200 * 1000);
  EXPECT_TRUE(sink.send(out)) << sink.status();
  EXPECT_NE(sink.status().find("transmitting"), std::string::npos);
}

TEST(SocketCanFactory, TopicMapIds) {
  const std::vector<uint32_t> ids = topicMapIds();
  auto has = [&](uint32_t id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
  EXPECT_TRUE(has(0xB4));   // SPEED -> /car/state
  EXPECT_TRUE(has(0x1D2));  // PCM_CRUISE -> /car/cruise
  EXPECT_TRUE(has(0x180));  // TRACK_A_0 -> /car/radar/tracks
  EXPECT_FALSE(has(0x343)); // ACC_CONTROL is ours to send, not decoded
}

TEST(SocketCanFactory, MissingInterfaceKeepsTheSourceAndSaysWhy) {
  FrameSourceParams p;
  p.source = "socketcan";
  p.interface = "mwnosuch0,mwnosuch1";
  std::string error;
  auto src = makeFrameSource(p, &error);
  ASSERT_TRUE(src) << error;
  EXPECT_EQ(src->describe(), "socketcan:mwnosuch0,mwnosuch1");
  Frame f;
  EXPECT_EQ(src->read(&f, 0.2), ReadStatus::kTimeout);
  std::vector<std::pair<std::string, std::string>> kv;
  std::string problem;
  ASSERT_TRUE(socketCanDiagnostics(src.get(), &kv, &problem));
  EXPECT_NE(problem.find("mwnosuch0"), std::string::npos) << problem;
  EXPECT_NE(problem.find("mwnosuch1"), std::string::npos) << problem;
  p.interface = "";
  EXPECT_FALSE(makeFrameSource(p, &error));
  EXPECT_NE(error.find("interface"), std::string::npos);
  p.interface = "can0";
  p.socketcan_id_filter = "0xB4,bogus";
  EXPECT_FALSE(makeFrameSource(p, &error));
}

TEST(SocketCanFactory, TwoBusesFromOneSourceWithTopicMapFilter) {
  REQUIRE_SOCKETCAN();
  if (if_nametoindex(testIface2().c_str()) == 0) {
    if (std::getenv("MW_REQUIRE_SOCKETCAN")) FAIL() << "no interface " << testIface2();
    GTEST_SKIP() << "no interface " << testIface2();
  }
  FrameSourceParams p;
  p.source = "socketcan";
  p.interface = testIface() + "," + testIface2();
  p.socketcan_id_filter = "topics";
  std::string error;
  auto src = makeFrameSource(p, &error);
  ASSERT_TRUE(src) << error;
  Frame f;
  src->read(&f, 0.05);  // opens both
  rawSend(0x123, {9}, testIface());        // not in the topic map: filtered in the kernel
  rawSend(0x0B4, {1, 2, 3, 4, 5, 6, 7, 8}, testIface());
  rawSend(0x180, {1, 2, 3, 4, 5, 6, 7, 8}, testIface2());
  std::vector<std::pair<int, uint32_t>> got;
  while (got.size() < 3 && src->read(&f, 0.3) == ReadStatus::kFrame) got.emplace_back(f.bus, f.id);
  ASSERT_EQ(got.size(), 2u);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got[0], std::make_pair(0, 0x0B4u));  // powertrain: first interface, bus 0
  EXPECT_EQ(got[1], std::make_pair(1, 0x180u));  // radar: second interface, bus 1
  std::vector<std::pair<std::string, std::string>> kv;
  std::string problem;
  ASSERT_TRUE(socketCanDiagnostics(src.get(), &kv, &problem));
  EXPECT_TRUE(problem.empty()) << problem;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
