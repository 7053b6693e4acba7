// can_to_bag: a candump or libpanda/strym CSV log -> a bag with the topics the node publishes
// (/car/state, /car/cruise, /car/lead, /car/radar/tracks, /car/can/rx), stamped with the log's
// times. Usage: can_to_bag [--format candump|csv] [--no-raw] LOG OUT.bag   ("-": standard input)
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <rosbag/bag.h>

#include "can_to_ros/ros/ros_conversions.h"
#include "can_to_ros/core/log_sources.h"

using namespace can_to_ros;

namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "can_to_bag: %s\n", why);
  std::fprintf(stderr,
               "usage: can_to_bag [--format candump|csv] [--no-raw] LOG OUT.bag\n"
               "LOG '-' reads standard input; without --format, *.csv is CSV, anything else candump.\n"
               "Writes /car/state, /car/cruise, /car/lead, /car/radar/tracks and (unless --no-raw)\n"
               "every frame on /car/can/rx, then a summary to stderr.\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string format_name, log, out;
  bool raw = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--format" && i + 1 < argc) format_name = argv[++i];
    else if (a == "--no-raw") raw = false;
    else if (a == "-h" || a == "--help") { usage(nullptr); return 0; }
    else if (!a.empty() && a[0] == '-' && a != "-") return usage(("unknown option " + a).c_str());
    else if (log.empty()) log = a;
    else if (out.empty()) out = a;
    else return usage("too many arguments");
  }
  if (log.empty() || out.empty()) return usage("need LOG and OUT.bag");
  LogFormat format = guessLogFormat(log);
  if (!format_name.empty() && !parseLogFormat(format_name, &format))
    return usage(("unknown --format " + format_name).c_str());
  std::unique_ptr<LogFrameSource> src;
  try {
    src = std::make_unique<LogFrameSource>(log, format);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_to_bag: %s\n", e.what());
    return 2;
  }
  ros::Time::init();
  rosbag::Bag bag;
  try {
    bag.open(out, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_to_bag: cannot write %s: %s\n", out.c_str(), e.what());
    return 2;
  }
  VehicleStateAssembler assembler;
  std::map<std::string, uint64_t> written;
  Frame f;
  ReadStatus st;
  uint64_t next_progress = 100000;
  double first_s = -1, last_s = 0;
  try {
    while ((st = src->read(&f, 0)) == ReadStatus::kFrame) {
      const ros::Time stamp = toRosTime(f.stamp_s);
      if (first_s < 0) first_s = f.stamp_s;
      last_s = f.stamp_s;
      const uint32_t publish = assembler.onFrame(f);
      if (raw) {
        bag.write("/car/can/rx", stamp, toMsg(f));
        ++written["/car/can/rx"];
      }
      namespace t = dbc::topics;
      if (publish & t::kVehicleState) {
        bag.write("/car/state", stamp, toMsg(assembler.vehicleState(), "base_link"));
        ++written["/car/state"];
      }
      if (publish & t::kCruise) {
        bag.write("/car/cruise", stamp, toMsg(assembler.cruiseState(), "base_link"));
        ++written["/car/cruise"];
      }
      if (publish & t::kLead) {
        bag.write("/car/lead", stamp, toMsg(assembler.leadVehicle(), "base_link"));
        ++written["/car/lead"];
      }
      if (publish & t::kRadarTracks) {
        bag.write("/car/radar/tracks", stamp, toMsg(assembler.radarCycle(), "radar"));
        ++written["/car/radar/tracks"];
      }
      if (src->counters().frames >= next_progress) {  // progress on long logs
        std::fprintf(stderr, "can_to_bag: %llu frames, %.1f s of log\n", (unsigned long long)src->counters().frames,
                     last_s - first_s);
        next_progress += 100000;
      }
    }
    bag.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_to_bag: writing %s failed: %s\n", out.c_str(), e.what());
    return 1;
  }
  const LogCounters& lc = src->counters();
  const RxCounters& c = assembler.counters();
  std::fprintf(stderr,
               "can_to_bag: %s -> %s: %.1f s, %llu lines, %llu frames (%llu decoded, %llu bad length, %llu bad "
               "checksum, %llu unknown id, %llu on another bus), %llu bad lines",
               src->describe().c_str(), out.c_str(), first_s < 0 ? 0.0 : last_s - first_s,
               (unsigned long long)lc.lines, (unsigned long long)lc.frames, (unsigned long long)c.decoded,
               (unsigned long long)c.bad_length, (unsigned long long)c.bad_checksum,
               (unsigned long long)c.unknown_id, (unsigned long long)c.other_bus, (unsigned long long)lc.bad_lines);
  if (lc.bad_lines)
    std::fprintf(stderr, " (first: line %llu, %s)", (unsigned long long)lc.first_bad_line, lc.first_bad_reason.c_str());
  std::fprintf(stderr, "\ncan_to_bag: wrote");
  for (const auto& kv : written) std::fprintf(stderr, " %s %llu", kv.first.c_str(), (unsigned long long)kv.second);
  std::fprintf(stderr, "\n");
  if (st == ReadStatus::kError) return 1;
  if (lc.frames == 0) {
    std::fprintf(stderr, "can_to_bag: no frame in %s: is it a %s log?\n", src->describe().c_str(),
                 format == LogFormat::kCsv ? "CSV" : "candump");
    return 1;
  }
  return 0;
}
