// can_decode: a candump or libpanda/strym CSV log to JSON lines, one object per frame:
//   {"t":..., "bus":..., "id":..., "name":..., "signals":{...}, "checksum_ok":...}
// Usage: can_decode [--dbc FILE] [--format candump|csv] LOG   ("-": standard input)
// The codec is generated at build time, so --dbc selects one of the DBCs compiled in
// (--list-dbcs); it is matched by file name.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "can_to_ros/core/codec_registry.h"
#include "can_to_ros/core/log_sources.h"

using namespace can_to_ros;

namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "can_decode: %s\n", why);
  std::fprintf(stderr,
               "usage: can_decode [--dbc FILE] [--format candump|csv] LOG\n"
               "       can_decode --list-dbcs\n"
               "LOG '-' reads standard input. Without --format, *.csv is CSV, anything else candump.\n"
               "Writes one JSON object per frame to stdout (t, bus, id, name, signals, checksum_ok),\n"
               "a summary with the counts of bad lines and frames to stderr.\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dbc_name, format_name, log;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dbc" && i + 1 < argc) dbc_name = argv[++i];
    else if (a == "--format" && i + 1 < argc) format_name = argv[++i];
    else if (a == "--list-dbcs") {
      for (const CompiledDbc& d : compiledDbcs()) std::printf("%s (%d messages)\n", d.file, d.message_count);
      return 0;
    } else if (a == "-h" || a == "--help") {
      usage(nullptr);
      return 0;
    }
    else if (!a.empty() && a[0] == '-' && a != "-") return usage(("unknown option " + a).c_str());
    else if (log.empty()) log = a;
    else return usage("more than one LOG");
  }
  if (log.empty()) return usage("no LOG given");
  const CompiledDbc* dbc = dbc_name.empty() ? &compiledDbcs().front() : findCompiledDbc(dbc_name);
  if (!dbc) {
    std::string known;
    for (const CompiledDbc& d : compiledDbcs()) known += std::string(" ") + d.file;
    std::fprintf(stderr, "can_decode: DBC '%s' is not compiled in (compiled in:%s); the codec is generated "
                 "at build time: rebuild with -DCAN_TO_ROS_DBC=%s to use another DBC\n",
                 dbc_name.c_str(), known.c_str(), dbc_name.c_str());
    return 2;
  }
  LogFormat format = guessLogFormat(log);
  if (!format_name.empty() && !parseLogFormat(format_name, &format))
    return usage(("unknown --format " + format_name + " (candump or csv)").c_str());

  std::unique_ptr<LogFrameSource> src;
  try {
    src = std::make_unique<LogFrameSource>(log, format);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_decode: %s\n", e.what());
    return 2;
  }
  std::ios::sync_with_stdio(false);
  Frame f;
  std::string json;
  uint64_t decoded = 0, bad_length = 0, bad_checksum = 0, unknown = 0;
  ReadStatus st;
  while ((st = src->read(&f, 0)) == ReadStatus::kFrame) {
    switch (frameToJson(*dbc, f, &json)) {
      case codec::DecodeStatus::kOk: ++decoded; break;
      case codec::DecodeStatus::kBadLength: ++bad_length; break;
      case codec::DecodeStatus::kBadChecksum: ++bad_checksum; break;
      case codec::DecodeStatus::kUnknownId: ++unknown; break;
    }
    std::cout << json << '\n';
  }
  std::cout.flush();
  const LogCounters& c = src->counters();
  std::fprintf(stderr,
               "can_decode: %s with %s: %llu lines, %llu frames (%llu decoded, %llu bad length, %llu bad "
               "checksum, %llu unknown id), %llu bad lines",
               src->describe().c_str(), dbc->file, (unsigned long long)c.lines, (unsigned long long)c.frames,
               (unsigned long long)decoded, (unsigned long long)bad_length, (unsigned long long)bad_checksum,
               (unsigned long long)unknown, (unsigned long long)c.bad_lines);
  if (c.bad_lines) std::fprintf(stderr, " (first: line %llu, %s)", (unsigned long long)c.first_bad_line,
                                c.first_bad_reason.c_str());
  std::fprintf(stderr, "\n");
  if (st == ReadStatus::kError) {
    std::fprintf(stderr, "can_decode: read error on %s\n", src->describe().c_str());
    return 1;
  }
  if (c.frames == 0) {
    std::fprintf(stderr, "can_decode: no frame in %s: is it a %s log?\n", src->describe().c_str(),
                 format == LogFormat::kCsv ? "CSV" : "candump");
    return 1;
  }
  return 0;
}
