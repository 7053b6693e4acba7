// socketcan_bench: the receive path at a given bus load (not a test; see README_vehicle_io.md).
//
//   socketcan_bench bus --iface vcan0 [--rate 10000] [--seconds 10]
//       A generator thread writes a RAV4-like mix of frames (valid checksums, powertrain and
//       radar ids) onto the interface at --rate frames/s. The measured thread runs the receiver
//       nodelet's own per-frame code: SocketCanSource::read (recvmsg + kernel stamp),
//       VehicleStateAssembler::onFrame (generated codec), the can_to_ros messages built
//       (car/can/rx for every frame, the typed ones when due) and serialized as roscpp does for
//       a subscriber. Reports its CPU share of one core (getrusage RUSAGE_THREAD over wall time)
//       and the latency from the kernel receive stamp to the serialized message (p50/p99/max).
//       Needs SocketCAN (runs in the qemu guest: test/qemu_socketcan_bench.sh).
//   socketcan_bench reference [--frames 200000]
//       The same per-frame work from memory (no socket): ns per frame. Run on the host and in
//       the guest in the same session, the ratio is the emulation's slowdown for this code.
//   socketcan_bench publish [--rate 10000] [--seconds 10] [--wait-for rx|state]  (ROS master)
//   socketcan_bench subscribe [--seconds 15] [--topic rx|state]                 (ROS master)
//       The host half of the path, with real roscpp publishing: frames made in memory at --rate
//       (stamped with CLOCK_REALTIME when made, standing in for the kernel stamp), assembled and
//       published as the receiver does (car/can/rx for every frame + typed topics) to a
//       subscriber in another process over TCP (--wait-for/--topic rx: a recorder of every
//       frame; state: a controller on car/state only). publish reports the process's CPU share (all
//       its threads, roscpp's included); subscribe reports stamp -> received latency.
//   socketcan_bench syscall-reference [--frames 200000]
//       poll + recvmsg with SO_TIMESTAMPNS on a UNIX datagram socketpair: the cost of the
//       receive system calls on a kernel without AF_CAN (a stand-in, not SocketCAN itself).
// Output: one JSON object on stdout.
#include <poll.h>
#include <pthread.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <ros/ros.h>
#include <ros/serialization.h>

#include "can_to_ros/dbc/codec.h"
#include "can_to_ros/core/socketcan.h"
#include "can_to_ros/core/vehicle_state_assembler.h"
#include "can_to_ros/ros/receive_path.h"  // the receiver nodelet's per-frame code

using namespace can_to_ros;

namespace {

double threadCpu_s() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

template <class M>
void encodeInto(const M& m, std::vector<Frame>* out, uint8_t bus) {
  Frame f;
  f.id = M::kId;
  f.dlc = M::kLength;
  f.bus = bus;
  m.encode(f.data.data());
  out->push_back(f);
}

// One 10 ms slice of a RAV4-like bus: powertrain messages, the 16+16 radar tracks, and a few
// ids the DBC does not know (they are received and published on car/can/rx too).
std::vector<Frame> busMix() {
  std::vector<Frame> v;
  dbc::Speed speed;
  speed.speed = 88.0;
  encodeInto(speed, &v, 0);
  dbc::WheelSpeeds ws;
  ws.wheel_speed_fl = ws.wheel_speed_fr = ws.wheel_speed_rl = ws.wheel_speed_rr = 88.0;
  encodeInto(ws, &v, 0);
  dbc::PcmCruise pc;
  pc.cruise_active = true;
  pc.cruise_state = 8;
  pc.gas_released = true;
  encodeInto(pc, &v, 0);
  dbc::PcmCruise2 pc2;
  pc2.main_on = true;
  pc2.set_speed = 100;
  encodeInto(pc2, &v, 0);
  dbc::GearPacket gp;
  encodeInto(gp, &v, 0);
  dbc::DsuCruise dsu;
  dsu.lead_distance = 40;
  encodeInto(dsu, &v, 0);
  for (int i = 0; i < 16; ++i) {
    Frame a;
    a.id = 0x180 + i;
    a.dlc = 8;
    a.bus = 1;
    a.data = {0x00, 0x21, 0x30, 0xFC, 0x40, 0x03, 0xC1, 0x00};
    a.data[7] = codec::toyotaChecksum(a.id, a.data.data(), 8);
    v.push_back(a);
    Frame b;
    b.id = 0x190 + i;
    b.dlc = 8;
    b.bus = 1;
    b.data = {0x00, 0x00, 0x50, 0, 0, 0, 0, 0};
    b.data[7] = codec::toyotaChecksum(b.id, b.data.data(), 8);
    v.push_back(b);
  }
  for (uint32_t id : {0x2C1u, 0x3B7u, 0x24u, 0x25u}) {
    Frame u;
    u.id = id;
    u.dlc = 8;
    v.push_back(u);
  }
  return v;
}

// What the receiver does per frame after read(): the nodelet's own receiveFrame()
// (ros/receive_path.h), with an output that serializes (no master) or publishes (real publishers).
struct Publishers {
  ros::Publisher rx, state, cruise, lead, tracks;
};
struct BenchOut {
  uint64_t bytes = 0, typed = 0;
  Publishers* pubs = nullptr;
  template <class M>
  void out(const M& m, ros::Publisher* pub, bool typed_message) {
    typed += typed_message ? 1 : 0;
    if (pubs != nullptr) {
      pub->publish(m);
      return;
    }
    ros::SerializedMessage s = ros::serialization::serializeMessage(m);
    bytes += s.num_bytes;
  }
  // The receiver builds car/can/rx only while someone listens; the benchmark is that listener.
  bool wantsRaw() const { return true; }
  void raw(const CanFrame& m) { out(m, pubs ? &pubs->rx : nullptr, false); }
  void state(const VehicleState& m, const VehicleStateData&) { out(m, pubs ? &pubs->state : nullptr, true); }
  void cruise(const CruiseState& m, const CruiseStateData&) { out(m, pubs ? &pubs->cruise : nullptr, true); }
  void lead(const LeadVehicle& m) { out(m, pubs ? &pubs->lead : nullptr, true); }
  void tracks(const RadarTracks& m, const RadarCycleData&) { out(m, pubs ? &pubs->tracks : nullptr, true); }
};
struct Pipeline {
  VehicleStateAssembler assembler{VehicleStateAssembler::Config{-1, -1}};
  std::mutex mutex;
  ReceiveFrameIds ids;
  BenchOut sink;
  void run(const Frame& f) { receiveFrame(f, assembler, mutex, ids, sink); }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

std::string arg(int argc, char** argv, const char* key, const char* dflt) {
  for (int i = 2; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], key) == 0) return argv[i + 1];
  return dflt;
}

int runReference(long frames) {
  const std::vector<Frame> mix = busMix();
  Pipeline p;
  const double c0 = threadCpu_s();
  for (long i = 0; i < frames; ++i) {
    Frame f = mix[i % mix.size()];
    f.stamp_s = 1.0 + i * 1e-4;
    p.run(f);
  }
  const double cpu = threadCpu_s() - c0;
  std::printf("{\"mode\":\"reference\",\"frames\":%ld,\"cpu_ns_per_frame\":%.1f,\"typed_messages\":%llu}\n",
              frames, 1e9 * cpu / frames, (unsigned long long)p.sink.typed);
  return 0;
}

int runSyscallReference(long frames) {
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_DGRAM, 0, sv) != 0) return 1;
  const int on = 1;
  setsockopt(sv[1], SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
  std::atomic<bool> done{false};
  std::thread writer([&] {
    can_frame cf{};
    for (long i = 0; i < frames; ++i) {
      while (write(sv[0], &cf, sizeof(cf)) < 0) usleep(10);
    }
    done = true;
  });
  const double c0 = threadCpu_s();
  long got = 0;
  while (got < frames) {
    pollfd pf{sv[1], POLLIN, 0};
    poll(&pf, 1, 100);
    can_frame cf{};
    iovec iov{&cf, sizeof(cf)};
    alignas(cmsghdr) char control[128];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    if (recvmsg(sv[1], &msg, MSG_DONTWAIT) > 0) ++got;
  }
  const double cpu = threadCpu_s() - c0;
  writer.join();
  std::printf("{\"mode\":\"syscall-reference\",\"frames\":%ld,\"cpu_ns_per_frame\":%.1f}\n", frames,
              1e9 * cpu / frames);
  return 0;
}

int runBus(const std::string& iface, double rate, double seconds) {
  SocketCanOptions o;
  o.iface = iface;
  SocketCanSource src(o);
  Frame f;
  src.read(&f, 0.1);
  if (!src.connected()) {
    std::fprintf(stderr, "socketcan_bench: %s\n", src.status().c_str());
    return 1;
  }
  const std::vector<Frame> mix = busMix();
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> sent{0}, send_fail{0};
  std::thread gen([&] {
    const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(iface.c_str()));
    bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
    setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
    // 1 ms ticks, rate/1000 frames each (10 per tick at 10,000 frames/s).
    const double per_tick = rate / 1000.0;
    double owed = 0;
    size_t k = 0;
    timespec wake{};
    clock_gettime(CLOCK_MONOTONIC, &wake);
    while (!stop) {
      owed += per_tick;
      while (owed >= 1.0) {
        const Frame& m = mix[k++ % mix.size()];
        can_frame cf{};
        cf.can_id = m.id;
        cf.can_dlc = m.dlc;
        std::memcpy(cf.data, m.data.data(), 8);
        if (write(fd, &cf, sizeof(cf)) == sizeof(cf)) ++sent;
        else ++send_fail;
        owed -= 1.0;
      }
      wake.tv_nsec += 1000000;
      if (wake.tv_nsec >= 1000000000L) wake.tv_nsec -= 1000000000L, ++wake.tv_sec;
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    }
    close(fd);
  });

  Pipeline p;
  std::vector<double> latency_s;
  latency_s.reserve(static_cast<size_t>(rate * seconds * 1.2));
  // 1 s warm-up, then the measured window.
  const double t_start = monotonicNow_s();
  while (monotonicNow_s() - t_start < 1.0) {
    if (src.read(&f, 0.1) == ReadStatus::kFrame) p.run(f);
  }
  const uint64_t frames0 = src.counters().frames, sent0 = sent;
  const double c0 = threadCpu_s(), w0 = monotonicNow_s();
  while (monotonicNow_s() - w0 < seconds) {
    if (src.read(&f, 0.1) != ReadStatus::kFrame) continue;
    p.run(f);
    latency_s.push_back(realtimeNow_s() - f.stamp_s);
  }
  const double cpu = threadCpu_s() - c0, wall = monotonicNow_s() - w0;
  const uint64_t frames = src.counters().frames - frames0, gen_sent = sent - sent0;
  stop = true;
  gen.join();
  std::printf(
      "{\"mode\":\"bus\",\"iface\":\"%s\",\"target_rate\":%.0f,\"seconds\":%.2f,"
      "\"generated_per_s\":%.0f,\"received_per_s\":%.0f,\"kernel_drops\":%llu,"
      "\"send_failures\":%llu,\"cpu_share_of_one_core\":%.4f,\"cpu_ns_per_frame\":%.1f,"
      "\"latency_p50_ms\":%.4f,\"latency_p99_ms\":%.4f,\"latency_max_ms\":%.4f,"
      "\"typed_messages\":%llu,\"serialized_bytes\":%llu}\n",
      iface.c_str(), rate, wall, gen_sent / wall, frames / wall,
      (unsigned long long)src.counters().kernel_drops, (unsigned long long)send_fail.load(),
      cpu / wall, 1e9 * cpu / std::max<uint64_t>(frames, 1), 1e3 * percentile(latency_s, 0.5),
      1e3 * percentile(latency_s, 0.99), 1e3 * percentile(latency_s, 1.0),
      (unsigned long long)p.sink.typed, (unsigned long long)p.sink.bytes);
  return 0;
}

double processCpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

int runPublish(int argc, char** argv, double rate, double seconds) {
  ros::init(argc, argv, "socketcan_bench_publish", ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  Publishers pubs;
  pubs.rx = nh.advertise<CanFrame>("bench/car/can/rx", 2000);
  pubs.state = nh.advertise<VehicleState>("bench/car/state", 20);
  pubs.cruise = nh.advertise<CruiseState>("bench/car/cruise", 20);
  pubs.lead = nh.advertise<LeadVehicle>("bench/car/lead", 20);
  pubs.tracks = nh.advertise<RadarTracks>("bench/car/radar/tracks", 20);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // Wait for the subscriber (on rx: recording every frame; on state: a controller).
  const std::string wait_for = arg(argc, argv, "--wait-for", "rx");
  ros::Publisher* waited = wait_for == "state" ? &pubs.state : &pubs.rx;
  const double give_up = monotonicNow_s() + 20;
  while (waited->getNumSubscribers() == 0 && monotonicNow_s() < give_up) usleep(50000);
  if (waited->getNumSubscribers() == 0) {
    std::fprintf(stderr, "socketcan_bench publish: no subscriber on %s\n", waited->getTopic().c_str());
    return 1;
  }
  usleep(500000);
  const std::vector<Frame> mix = busMix();
  Pipeline p;
  p.sink.pubs = &pubs;
  const double per_tick = rate / 1000.0;
  double owed = 0;
  size_t k = 0;
  uint64_t frames = 0;
  timespec wake{};
  clock_gettime(CLOCK_MONOTONIC, &wake);
  const double c0 = processCpu_s(), w0 = monotonicNow_s();
  while (monotonicNow_s() - w0 < seconds) {
    owed += per_tick;
    while (owed >= 1.0) {
      Frame f = mix[k++ % mix.size()];
      f.stamp_s = realtimeNow_s();  // stands in for the kernel receive stamp
      p.run(f);
      ++frames;
      owed -= 1.0;
    }
    wake.tv_nsec += 1000000;
    if (wake.tv_nsec >= 1000000000L) wake.tv_nsec -= 1000000000L, ++wake.tv_sec;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
  }
  const double cpu = processCpu_s() - c0, wall = monotonicNow_s() - w0;
  std::printf("{\"mode\":\"publish\",\"subscribed\":\"%s\",\"frames_per_s\":%.0f,\"seconds\":%.2f,"
              "\"process_cpu_share_of_one_core\":%.4f,\"cpu_ns_per_frame\":%.1f,\"typed_messages\":%llu}\n",
              waited->getTopic().c_str(), frames / wall, wall, cpu / wall, 1e9 * cpu / std::max<uint64_t>(frames, 1),
              (unsigned long long)p.sink.typed);
  std::fflush(stdout);
  usleep(500000);
  ros::shutdown();
  return 0;
}

int runSubscribe(int argc, char** argv, double seconds) {
  ros::init(argc, argv, "socketcan_bench_subscribe", ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  std::vector<double> latency_s;
  latency_s.reserve(200000);
  double first = 0;
  auto record = [&](const ros::Time& stamp) {
    const double now = realtimeNow_s();
    if (first == 0) first = monotonicNow_s();
    if (monotonicNow_s() - first > 0.5) latency_s.push_back(now - stamp.toSec());
  };
  ros::Subscriber sub;
  if (arg(argc, argv, "--topic", "rx") == "state") {
    sub = nh.subscribe<VehicleState>("bench/car/state", 100,
        [&](const VehicleState::ConstPtr& m) { record(m->header.stamp); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  } else {
    sub = nh.subscribe<CanFrame>("bench/car/can/rx", 2000,
        [&](const CanFrame::ConstPtr& m) { record(m->header.stamp); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  ros::AsyncSpinner spinner(1);  // callbacks as soon as they arrive (no polling delay)
  spinner.start();
  const double end = monotonicNow_s() + seconds;
  while (ros::ok() && monotonicNow_s() < end) usleep(100000);
  spinner.stop();
  std::printf("{\"mode\":\"subscribe\",\"messages\":%zu,\"latency_p50_ms\":%.4f,"
              "\"latency_p99_ms\":%.4f,\"latency_max_ms\":%.4f}\n",
              latency_s.size(), 1e3 * percentile(latency_s, 0.5), 1e3 * percentile(latency_s, 0.99),
              1e3 * percentile(latency_s, 1.0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: socketcan_bench bus --iface IF [--rate 10000] [--seconds 10]\n"
                         "       socketcan_bench reference [--frames N]\n"
                         "       socketcan_bench syscall-reference [--frames N]\n");
    return 2;
  }
  const std::string mode = argv[1];
  if (mode == "reference") return runReference(std::atol(arg(argc, argv, "--frames", "200000").c_str()));
  if (mode == "syscall-reference")
    return runSyscallReference(std::atol(arg(argc, argv, "--frames", "200000").c_str()));
  if (mode == "publish")
    return runPublish(argc, argv, std::atof(arg(argc, argv, "--rate", "10000").c_str()),
                      std::atof(arg(argc, argv, "--seconds", "10").c_str()));
  if (mode == "subscribe")
    return runSubscribe(argc, argv, std::atof(arg(argc, argv, "--seconds", "15").c_str()));
  if (mode == "bus")
    return runBus(arg(argc, argv, "--iface", "vcan0"), std::atof(arg(argc, argv, "--rate", "10000").c_str()),
                  std::atof(arg(argc, argv, "--seconds", "10").c_str()));
  std::fprintf(stderr, "socketcan_bench: unknown mode %s\n", mode.c_str());
  return 2;
}
