// can_to_bag: a candump or libpanda/strym CSV log -> a bag with the topics the node publishes
// (/car/state, /car/cruise, /car/lead, /car/radar/tracks, /car/can/rx), stamped with the log's
// times. Usage: can_to_bag [--format candump|csv] [--no-raw] [--lz4] [--force] LOG OUT.bag
// ("-": stdin). --lz4 compresses the chunks: a third of the size, and about 30 % less CPU, as
// rosbag then writes each chunk once instead of seeking and re-reading the file per message.
// The bag is written to a temporary file in OUT's folder and renamed to OUT only when it is
// complete: a failed or interrupted run leaves neither a partial OUT nor a destroyed old one.
// Exit 0 with a summary on stderr; 2 with one line on stderr on any failure.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <rosbag/bag.h>

#include "can_to_ros/core/log_sources.h"
#include "can_to_ros/ros/ros_conversions.h"

using namespace can_to_ros;

namespace {

constexpr const char* kUsage =
    "usage: can_to_bag [--format candump|csv] [--no-raw] [--lz4] [--force] LOG OUT.bag\n"
    "LOG '-' reads standard input; without --format, *.csv is CSV, anything else candump.\n"
    "Writes /car/state, /car/cruise, /car/lead, /car/radar/tracks and (unless --no-raw)\n"
    "every frame on /car/can/rx, then a summary to stderr. --lz4: LZ4-compressed chunks (rosbag\n"
    "and rosbag_storage read them). An existing OUT is replaced only\n"
    "with --force, and only once the new bag is complete.\n"
    "Exit 0; 2 on a usage error, an unreadable log, a log without any frame or a failed write.\n";

// A bag stamp is a ros::Time: 1 ns (rosbag's TIME_MIN) up to 2^32 s; fromSec rounds to the
// nanosecond, so the top is kept half a microsecond below 2^32 (the double's spacing there).
constexpr double kMinBagStamp_s = 1e-9;
constexpr double kMaxBagStamp_s = 4294967295.999999;

// The temporary bag, removed on failure and by SIGINT/SIGTERM/SIGHUP (unlink is async-signal-safe).
char g_tmp_path[4096] = "";

void removeTmp() {
  if (g_tmp_path[0]) ::unlink(g_tmp_path);
  g_tmp_path[0] = '\0';
}

extern "C" void onSignal(int sig) {
  if (g_tmp_path[0]) ::unlink(g_tmp_path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

int fail(const std::string& why) {
  removeTmp();
  std::fprintf(stderr, "can_to_bag: %s\n", why.c_str());
  return 2;
}
int usageError(const std::string& why) {
  return fail(why + " (usage: can_to_bag [--format candump|csv] [--no-raw] [--lz4] [--force] LOG OUT.bag; --help)");
}

std::string folderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// Topics written, counted without a map look-up per message.
enum Topic { kRx, kState, kCruise, kLead, kTracks, kTopicCount };
constexpr const char* kTopicNames[kTopicCount] = {"/car/can/rx", "/car/state", "/car/cruise", "/car/lead",
                                                  "/car/radar/tracks"};

}  // namespace

int main(int argc, char** argv) {
  std::string format_name, log, out;
  bool raw = true, force = false, have_format = false, lz4 = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--format") {
      if (i + 1 >= argc) return usageError("--format needs a value");
      format_name = argv[++i];
      have_format = true;
    } else if (a == "--no-raw") {
      raw = false;
    } else if (a == "--force") {
      force = true;
    } else if (a == "--lz4") {
      lz4 = true;
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      return usageError("unknown option " + a);
    } else if (a.empty()) {
      return usageError("empty argument");
    } else if (log.empty()) {
      log = a;
    } else if (out.empty()) {
      out = a;
    } else {
      return usageError("too many arguments");
    }
  }
  if (log.empty() || out.empty()) return usageError("need LOG and OUT.bag");
  if (out == "-") return usageError("OUT.bag cannot be standard output");
  LogFormat format = guessLogFormat(log);
  if (have_format && !parseLogFormat(format_name, &format))
    return usageError("unknown --format '" + format_name + "' (candump or csv)");

  // OUT: never the log itself, never a directory, replaced only with --force.
  struct stat out_st {};
  const bool out_exists = ::stat(out.c_str(), &out_st) == 0;
  if (out_exists) {
    struct stat log_st {};
    const bool same = log == "-" ? ::fstat(STDIN_FILENO, &log_st) == 0 : ::stat(log.c_str(), &log_st) == 0;
    if (same && log_st.st_dev == out_st.st_dev && log_st.st_ino == out_st.st_ino)
      return fail("OUT " + out + " is the log itself: refusing to overwrite the input");
    if (S_ISDIR(out_st.st_mode)) return fail("OUT " + out + " is a directory");
    if (!force) return fail("OUT " + out + " exists: pass --force to replace it");
    if (!S_ISREG(out_st.st_mode)) return fail("OUT " + out + " is not a regular file");
  }

  std::unique_ptr<LogFrameSource> src;
  try {
    src = std::make_unique<LogFrameSource>(log, format);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  src->setStampRange(kMinBagStamp_s, kMaxBagStamp_s, "stamp outside what a bag can hold (1 ns .. 2^32 s)");

  // The temporary file: same folder as OUT, so the final rename is atomic and never crosses
  // file systems.
  const std::string folder = folderOf(out);
  const size_t slash = out.find_last_of('/');
  const std::string tmpl = folder + "/." + out.substr(slash == std::string::npos ? 0 : slash + 1) + ".XXXXXX";
  if (tmpl.size() >= sizeof g_tmp_path) return fail("OUT path too long");
  std::memcpy(g_tmp_path, tmpl.c_str(), tmpl.size() + 1);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) std::signal(sig, onSignal);
  const int tmp_fd = ::mkstemp(g_tmp_path);
  if (tmp_fd < 0) {
    g_tmp_path[0] = '\0';
    return fail("cannot create a temporary file in " + folder + ": " + std::strerror(errno));
  }
  const mode_t mask = ::umask(0);  // mkstemp makes it 0600: give the bag the mode a new file gets
  ::umask(mask);
  ::fchmod(tmp_fd, 0666 & ~mask);
  ::close(tmp_fd);
  const std::string tmp = g_tmp_path;

  ros::Time::init();
  rosbag::Bag bag;
  try {
    bag.open(tmp, rosbag::bagmode::Write);
    if (lz4) bag.setCompression(rosbag::compression::LZ4);
  } catch (const std::exception& e) {
    return fail("cannot write " + tmp + ": " + e.what());
  }
  VehicleStateAssembler assembler;
  uint64_t written[kTopicCount] = {};
  Frame f;
  ReadStatus st;
  uint64_t next_progress = 100000;
  double first_s = -1, last_s = 0;
  CanFrame rx;  // reused: its data vector keeps its capacity
  try {
    while ((st = src->read(&f, 0)) == ReadStatus::kFrame) {
      const ros::Time stamp = toRosTime(f.stamp_s);
      if (first_s < 0) first_s = f.stamp_s;
      last_s = f.stamp_s;
      const uint32_t publish = assembler.onFrame(f);
      if (raw) {
        rx.header.stamp = stamp;
        rx.bus = f.bus;
        rx.id = f.id;
        rx.is_extended = f.is_extended;
        rx.is_error = f.is_error;
        rx.dlc = f.dlc;
        rx.data.assign(f.data.begin(), f.data.begin() + (f.dlc <= f.data.size() ? f.dlc : f.data.size()));
        bag.write(kTopicNames[kRx], stamp, rx);
        ++written[kRx];
      }
      namespace t = dbc::topics;
      if (publish & t::kVehicleState) {
        bag.write(kTopicNames[kState], stamp, toMsg(assembler.vehicleState(), "base_link"));
        ++written[kState];
      }
      if (publish & t::kCruise) {
        bag.write(kTopicNames[kCruise], stamp, toMsg(assembler.cruiseState(), "base_link"));
        ++written[kCruise];
      }
      if (publish & t::kLead) {
        bag.write(kTopicNames[kLead], stamp, toMsg(assembler.leadVehicle(), "base_link"));
        ++written[kLead];
      }
      if (publish & t::kRadarTracks) {
        bag.write(kTopicNames[kTracks], stamp, toMsg(assembler.radarCycle(), "radar"));
        ++written[kTracks];
      }
      if (src->counters().frames >= next_progress) {  // progress on long logs
        std::fprintf(stderr, "can_to_bag: %llu frames, %.1f s of log\n", (unsigned long long)src->counters().frames,
                     last_s - first_s);
        next_progress += 100000;
      }
    }
  } catch (const std::exception& e) {
    return fail("writing " + out + " failed at line " + std::to_string(src->counters().lines) + ": " + e.what());
  }
  const LogCounters& lc = src->counters();
  char first_bad[400] = "";
  if (lc.bad_lines)
    std::snprintf(first_bad, sizeof first_bad, " (first: line %llu, %s)", (unsigned long long)lc.first_bad_line,
                  lc.first_bad_reason.c_str());
  if (st == ReadStatus::kError) return fail(src->error() + "; " + out + " not written");
  if (lc.frames == 0)
    return fail("no frame in " + src->describe() + " (" + std::to_string(lc.lines) + " lines, " +
                std::to_string(lc.bad_lines) + " bad" + first_bad + "): is it a " +
                (format == LogFormat::kCsv ? "CSV" : "candump") + " log? " + out + " not written");
  try {
    bag.close();
  } catch (const std::exception& e) {
    return fail("writing " + out + " failed: " + e.what());
  }
  if (::rename(tmp.c_str(), out.c_str()) != 0)
    return fail("cannot rename " + tmp + " to " + out + ": " + std::strerror(errno));
  g_tmp_path[0] = '\0';
  const RxCounters& c = assembler.counters();
  std::fprintf(stderr,
               "can_to_bag: %s -> %s: %.1f s, %llu lines, %llu frames (%llu decoded, %llu bad length, %llu bad "
               "checksum, %llu unknown id, %llu on another bus), %llu bad lines%s\ncan_to_bag: wrote",
               src->describe().c_str(), out.c_str(), last_s - first_s, (unsigned long long)lc.lines,
               (unsigned long long)lc.frames, (unsigned long long)c.decoded, (unsigned long long)c.bad_length,
               (unsigned long long)c.bad_checksum, (unsigned long long)c.unknown_id, (unsigned long long)c.other_bus,
               (unsigned long long)lc.bad_lines, first_bad);
  // sorted by name, as before
  for (int k : {kRx, kCruise, kLead, kTracks, kState})
    if (written[k]) std::fprintf(stderr, " %s %llu", kTopicNames[k], (unsigned long long)written[k]);
  std::fprintf(stderr, "\n");
  const std::string warning = coarseStampWarning(lc);
  if (!warning.empty()) std::fprintf(stderr, "can_to_bag: %s\n", warning.c_str());
  return 0;
}
