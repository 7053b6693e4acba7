// can_decode: a candump or libpanda/strym CSV log to JSON lines, one object per frame:
//   {"t":..., "bus":..., "id":..., "extended":..., "name":..., "signals":{...}, "checksum_ok":...}
// Usage: can_decode [--dbc FILE] [--format candump|csv] LOG   ("-": standard input)
// The codec is generated at build time, so --dbc selects one of the DBCs compiled in
// (--list-dbcs); it is matched by file name, and a file of that name must be the same DBC.
// Exit 0 with a summary on stderr; 2 with one line on stderr for a usage error, an unreadable
// or wrong file, a log without a single frame or a failed write.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "can_to_ros/core/codec_registry.h"
#include "can_to_ros/core/frame_json.h"
#include "can_to_ros/core/log_sources.h"

using namespace can_to_ros;

namespace {

constexpr const char* kUsage =
    "usage: can_decode [--dbc FILE] [--format candump|csv] LOG\n"
    "       can_decode --list-dbcs\n"
    "LOG '-' reads standard input. Without --format, *.csv is CSV, anything else candump.\n"
    "Writes one JSON object per frame to stdout (t, bus, id, extended, name, signals, checksum_ok,\n"
    "error), a summary with the counts of bad lines and frames to stderr. --dbc picks one of the\n"
    "DBCs compiled in (--list-dbcs) by file name; a file of that name must be that DBC.\n"
    "Exit 0; 2 on a usage error, an unreadable log, a log without any frame or a failed write.\n";

// Every failure: one line on stderr, exit 2.
int fail(const std::string& why) {
  std::fprintf(stderr, "can_decode: %s\n", why.c_str());
  return 2;
}
int usageError(const std::string& why) { return fail(why + " (usage: can_decode [--dbc FILE] [--format candump|csv] LOG; --help)"); }

std::string compiledList() {
  std::string known;
  for (const CompiledDbc& d : compiledDbcs()) known += std::string(known.empty() ? "" : ", ") + d.file;
  return known;
}

// The compiled-in DBC --dbc names, or an error: a file of that name that exists must be byte for
// byte the DBC the codec was generated from (a garbage or edited file is not silently replaced).
const CompiledDbc* selectDbc(const std::string& name, std::string* error) {
  if (name.empty()) return &compiledDbcs().front();
  const CompiledDbc* dbc = findCompiledDbc(name);
  if (!dbc) {
    *error = "DBC '" + name + "' is not compiled in (compiled in: " + compiledList() +
             "); the codec is generated at build time: rebuild with -DCAN_TO_ROS_DBC=" + name + " to use another DBC";
    return nullptr;
  }
  struct stat st {};
  if (::stat(name.c_str(), &st) != 0) return dbc;  // a name, not a file: the compiled-in one
  if (S_ISDIR(st.st_mode)) {
    *error = "--dbc " + name + " is a directory";
    return nullptr;
  }
  std::ifstream in(name, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) {
    *error = "cannot read --dbc " + name;
    return nullptr;
  }
  if (fnv1a64(bytes.str()) != dbc->file_fnv1a64) {
    *error = "--dbc " + name + " is not the " + dbc->file + " compiled in (its contents differ); the codec is "
             "generated at build time: rebuild with -DCAN_TO_ROS_DBC=" + name + " to decode with this file";
    return nullptr;
  }
  return dbc;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dbc_name, format_name, log;
  bool have_dbc = false, have_format = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dbc" || a == "--format") {
      if (i + 1 >= argc) return usageError(a + " needs a value");
      (a == "--dbc" ? dbc_name : format_name) = argv[++i];
      (a == "--dbc" ? have_dbc : have_format) = true;
    } else if (a == "--list-dbcs") {
      for (const CompiledDbc& d : compiledDbcs()) std::printf("%s (%d messages)\n", d.file, d.message_count);
      return 0;
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      return usageError("unknown option " + a);
    } else if (log.empty()) {
      if (a.empty()) return usageError("empty LOG");
      log = a;
    } else {
      return usageError("more than one LOG");
    }
  }
  if (log.empty()) return usageError("no LOG given");
  if (have_dbc && dbc_name.empty()) return usageError("empty --dbc");
  std::string error;
  const CompiledDbc* dbc = selectDbc(dbc_name, &error);
  if (!dbc) return fail(error);
  LogFormat format = guessLogFormat(log);
  if (have_format && !parseLogFormat(format_name, &format))
    return usageError("unknown --format '" + format_name + "' (candump or csv)");

  std::unique_ptr<LogFrameSource> src;
  try {
    src = std::make_unique<LogFrameSource>(log, format);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  const FrameJsonWriter json(*dbc);
  BlockWriter out(STDOUT_FILENO);
  Frame f;
  uint64_t decoded = 0, bad_length = 0, bad_checksum = 0, unknown = 0, error_frames = 0;
  ReadStatus st;
  while ((st = src->read(&f, 0)) == ReadStatus::kFrame) {
    char* p = out.reserve(json.maxBound() + 1);
    codec::DecodeStatus ds;
    p = json.write(f, p, &ds);
    *p++ = '\n';
    out.commit(p);
    if (f.is_error) {
      ++error_frames;
      continue;
    }
    switch (ds) {
      case codec::DecodeStatus::kOk: ++decoded; break;
      case codec::DecodeStatus::kBadLength: ++bad_length; break;
      case codec::DecodeStatus::kBadChecksum: ++bad_checksum; break;
      case codec::DecodeStatus::kUnknownId: ++unknown; break;
    }
  }
  if (!out.flush()) return fail("cannot write standard output: " + out.error());
  const LogCounters& c = src->counters();
  char first_bad[400] = "";
  if (c.bad_lines)
    std::snprintf(first_bad, sizeof first_bad, " (first: line %llu, %s)", (unsigned long long)c.first_bad_line,
                  c.first_bad_reason.c_str());
  if (st == ReadStatus::kError) return fail(src->error());
  if (c.frames == 0)
    return fail("no frame in " + src->describe() + " (" + std::to_string(c.lines) + " lines, " +
                std::to_string(c.bad_lines) + " bad" + first_bad + "): is it a " +
                (format == LogFormat::kCsv ? "CSV" : "candump") + " log?");
  std::fprintf(stderr,
               "can_decode: %s with the compiled-in %s: %llu lines, %llu frames (%llu decoded, %llu bad length, %llu bad "
               "checksum, %llu unknown id, %llu error frames), %llu bad lines%s\n",
               src->describe().c_str(),
               dbc->file, (unsigned long long)c.lines, (unsigned long long)c.frames, (unsigned long long)decoded,
               (unsigned long long)bad_length, (unsigned long long)bad_checksum, (unsigned long long)unknown,
               (unsigned long long)error_frames, (unsigned long long)c.bad_lines, first_bad);
  const std::string warning = coarseStampWarning(c);
  if (!warning.empty()) std::fprintf(stderr, "can_decode: %s\n", warning.c_str());
  return 0;
}
