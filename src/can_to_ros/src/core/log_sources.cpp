#include "can_to_ros/core/log_sources.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace can_to_ros {
namespace {

// Hex digit values by character, -1 for anything else (one table look-up per digit).
struct HexTable {
  int8_t v[256];
  constexpr HexTable() : v() {
    for (int c = 0; c < 256; ++c)
      v[c] = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
  }
};
constexpr HexTable kHex;

inline int hexDigit(char c) { return kHex.v[static_cast<unsigned char>(c)]; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
}

// The first space or tab (npos if none): a loop, as the fields are a few characters long.
inline size_t findBlank(std::string_view s) {
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] == ' ' || s[i] == '\t') return i;
  return std::string_view::npos;
}

bool parseHexU32(std::string_view s, uint32_t* out) {
  if (s.empty() || s.size() > 8) return false;
  uint32_t v = 0;
  for (char c : s) {
    const int d = hexDigit(c);
    if (d < 0) return false;
    v = (v << 4) | static_cast<uint32_t>(d);
  }
  *out = v;
  return true;
}

// Even number of hex digits, at most max_bytes bytes.
bool parseHexBytes(std::string_view s, uint8_t* out, size_t max_bytes, uint8_t* len) {
  if (s.size() % 2 != 0 || s.size() / 2 > max_bytes) return false;
  for (size_t i = 0; i < s.size(); i += 2) {
    const int hi = hexDigit(s[i]), lo = hexDigit(s[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i / 2] = static_cast<uint8_t>((hi << 4) | lo);
  }
  *len = static_cast<uint8_t>(s.size() / 2);
  return true;
}

// Seconds since the epoch up to the year 5000: anything beyond is a mangled field, not a time.
constexpr double kMaxStamp_s = 1e11;
static_assert(kMaxExponentRounding_s == 1e-3, "parseStamp compares the resolution's power of ten with -3");

// A time field: a finite, non-negative plain decimal (digits, an optional point and exponent;
// no sign, hex, inf or nan: strtod would read `0x10` as 16). *exp10 is its resolution as a power
// of ten ("12.25" -> -2, "1.58077E+09" -> 4).
const char* parseStamp(std::string_view s, double* out, int* exp10) {
  if (s.empty() || s.size() > 64) return "bad timestamp";
  const char* const b = s.data();
  const char* const e = b + s.size();
  const char* p = b;
  int frac_digits = 0, digits = 0;
  uint64_t mantissa = 0;  // the digits as an integer (used only when there are at most 19)
  for (unsigned d; p < e && (d = static_cast<unsigned>(*p - '0')) <= 9; ++p) mantissa = mantissa * 10 + d;
  digits = static_cast<int>(p - b);
  if (p < e && *p == '.') {
    const char* const f = ++p;
    for (unsigned d; p < e && (d = static_cast<unsigned>(*p - '0')) <= 9; ++p) mantissa = mantissa * 10 + d;
    frac_digits = static_cast<int>(p - f);
    digits += frac_digits;
  }
  if (digits == 0) return "bad timestamp";
  if (p == e && digits <= 19 && mantissa < (uint64_t{1} << 53) && frac_digits <= 22) {
    // Clinger's fast path: mantissa and 10^frac_digits are exact doubles, so one IEEE division
    // is the correctly rounded value, the same double strtod and from_chars give.
    static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const double v = static_cast<double>(mantissa) / kPow10[frac_digits];
    if (v > kMaxStamp_s) return "bad timestamp";
    *out = v;
    *exp10 = -frac_digits;
    return nullptr;
  }
  int exponent = 0;
  const bool has_exponent = p < e && (*p == 'e' || *p == 'E');
  if (has_exponent) {
    ++p;
    bool neg = false;
    if (p < e && (*p == '+' || *p == '-')) neg = *p++ == '-';
    if (p == e) return "bad timestamp";
    while (p < e && *p >= '0' && *p <= '9') {
      if (exponent < 10000) exponent = exponent * 10 + (*p - '0');
      ++p;
    }
    if (neg) exponent = -exponent;
  }
  if (p != e) return "bad timestamp";
  double v = 0;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v) || v < 0 || v > kMaxStamp_s)
    return "bad timestamp";
  *exp10 = exponent - frac_digits;
  if (has_exponent && *exp10 > -3)  // kMaxExponentRounding_s = 1e-3
    return "timestamp in exponent notation rounded to more than a millisecond (a spreadsheet's rounding?)";
  *out = v;
  return nullptr;
}

// A non-negative decimal integer of plain digits (no sign, exponent or point).
bool parseUInt(std::string_view s, uint64_t max, uint64_t* out) {
  if (s.empty() || s.size() > 20) return false;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    const uint64_t d = static_cast<uint64_t>(c - '0');
    if (v > (max - d) / 10) return false;
    v = v * 10 + d;
  }
  *out = v;
  return true;
}

LineParse bad(std::string* why, const char* reason) {
  if (why) *why = reason;
  return LineParse::kBad;
}

}  // namespace

bool isCanLength(unsigned n) {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

LineParse parseCandumpLine(std::string_view line, Frame* f, std::string* why, int* stamp_exp10) {
  line = trim(line);
  if (line.empty()) return bad(why, "empty line");
  if (line.front() == '#') return LineParse::kSkip;
  if (line.front() != '(') return bad(why, "no (timestamp)");
  size_t close = 1;
  while (close < line.size() && line[close] != ')') ++close;
  if (close == line.size()) return bad(why, "unterminated (timestamp)");
  // Fills *f in place (no copy of the 64-byte payload); on a bad line *f is unspecified.
  Frame& out = *f;
  out.is_extended = out.is_error = false;
  out.dlc = 0;
  int exp10 = 0;
  if (const char* e = parseStamp(line.substr(1, close - 1), &out.stamp_s, &exp10)) return bad(why, e);
  std::string_view rest = trim(line.substr(close + 1));
  const size_t sp = findBlank(rest);
  if (sp == std::string_view::npos) return bad(why, "missing interface or frame");
  const std::string_view iface = rest.substr(0, sp);
  std::string_view body = trim(rest.substr(sp));
  // An optional trailing direction token (" R" / " T" of newer can-utils).
  const size_t sp2 = findBlank(body);
  if (sp2 != std::string_view::npos) {
    const std::string_view tail = trim(body.substr(sp2));
    if (tail != "R" && tail != "T") return bad(why, "trailing garbage after the frame");
    body = body.substr(0, sp2);
  }
  // Bus: the interface's trailing decimal number (can0 -> 0, vcan1 -> 1); 0 if none.
  size_t d = iface.size();
  while (d > 0 && iface[d - 1] >= '0' && iface[d - 1] <= '9') --d;
  uint64_t bus = 0;
  if (d < iface.size() && !parseUInt(iface.substr(d), 255, &bus)) return bad(why, "bad interface number");
  out.bus = static_cast<uint8_t>(bus);

  size_t hash = 0;
  while (hash < body.size() && body[hash] != '#') ++hash;
  if (hash == body.size()) return bad(why, "no # between id and data");
  const std::string_view id = body.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) return bad(why, "id is neither 3 (standard) nor 8 (extended) hex digits");
  if (!parseHexU32(id, &out.id)) return bad(why, "id is not hex");
  if (id.size() == 8) {
    // candump writes an extended id masked to 29 bits, an error frame with CAN_ERR_FLAG: the
    // EFF and RTR flag bits above them mean the line did not come from candump.
    if (out.id & 0xC0000000u) return bad(why, "8-digit id with flag bits above the 29-bit id (EFF 0x80000000 / RTR 0x40000000)");
    out.is_error = (out.id & 0x20000000u) != 0;  // CAN_ERR_FLAG
    out.is_extended = !out.is_error;
    out.id &= 0x1FFFFFFFu;
  } else if (out.id > 0x7FF) {
    return bad(why, "standard id above 0x7FF");
  }
  std::string_view data = body.substr(hash + 1);
  size_t max_bytes = 8;
  bool fd = false;
  if (!data.empty() && data.front() == '#') {  // CAN FD: ##<flags nibble><data>
    if (data.size() < 2 || hexDigit(data[1]) < 0) return bad(why, "bad CAN FD flags");
    data = data.substr(2);
    max_bytes = 64;
    fd = true;
  } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    if (data.size() > 1 && !(data.size() == 2 && data[1] >= '0' && data[1] <= '8'))
      return bad(why, "bad remote frame (ID#R or ID#R<dlc 0-8>)");
    out.dlc = 0;  // remote frame: no payload
    out.data.fill(0);
    if (stamp_exp10) *stamp_exp10 = exp10;
    return LineParse::kFrame;
  }
  if (!parseHexBytes(data, out.data.data(), max_bytes, &out.dlc))
    return bad(why, fd ? "CAN FD data is not an even number of hex digits within 64 bytes"
                       : "data is not an even number of hex digits within 8 bytes (classic CAN)");
  if (fd && !isCanLength(out.dlc)) return bad(why, "CAN FD data of a length no DLC codes (0-8, 12, 16, 20, 24, 32, 48, 64 bytes)");
  std::memset(out.data.data() + out.dlc, 0, out.data.size() - out.dlc);  // as a fresh Frame
  if (stamp_exp10) *stamp_exp10 = exp10;
  return LineParse::kFrame;
}

LineParse parseCsvLine(std::string_view line, Frame* f, std::string* why, CsvColumns* columns, int* stamp_exp10) {
  line = trim(line);
  if (line.empty()) return bad(why, "empty line");
  constexpr size_t kMaxColumns = 32;
  std::string_view fields[kMaxColumns];
  size_t n = 0, start = 0;
  for (size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      if (n == kMaxColumns) return bad(why, "wrong column count (more than 32)");
      fields[n++] = trim(line.substr(start, i - start));
      start = i + 1;
    }
  }
  static const char* const kNames[] = {"Time", "Bus", "MessageID", "Message", "MessageLength"};
  bool header = false;
  for (const char* name : kNames) header |= fields[0] == name;
  if (header) {
    CsvColumns c;
    int* slots[] = {&c.time, &c.bus, &c.id, &c.message, &c.length};
    for (int k = 0; k < 5; ++k) {
      *slots[k] = -1;
      for (size_t i = 0; i < n; ++i)
        if (fields[i] == kNames[k]) *slots[k] = static_cast<int>(i);
      if (*slots[k] < 0) return bad(why, "CSV header without one of Time, Bus, MessageID, Message, MessageLength");
    }
    c.count = static_cast<int>(n);
    if (columns) *columns = c;
    return LineParse::kSkip;
  }
  const CsvColumns c = columns ? *columns : CsvColumns{};
  if (static_cast<int>(n) != c.count) return bad(why, "wrong column count");
  Frame out;
  int exp10 = 0;
  if (const char* e = parseStamp(fields[c.time], &out.stamp_s, &exp10))
    return bad(why, std::strcmp(e, "bad timestamp") == 0 ? "bad Time" : e);
  uint64_t bus = 0, id = 0, len = 0;
  if (!parseUInt(fields[c.bus], 255, &bus)) return bad(why, "bad Bus");
  std::string_view id_field = fields[c.id];
  if (id_field.size() > 2 && id_field[0] == '0' && (id_field[1] == 'x' || id_field[1] == 'X')) {
    uint32_t hex_id = 0;
    if (!parseHexU32(id_field.substr(2), &hex_id) || hex_id > 0x1FFFFFFF) return bad(why, "bad MessageID");
    id = hex_id;
  } else if (!parseUInt(id_field, 0x1FFFFFFF, &id)) {
    return bad(why, "bad MessageID (not a decimal integer)");
  }
  if (!parseUInt(fields[c.length], 64, &len)) return bad(why, "bad MessageLength");
  if (!isCanLength(static_cast<unsigned>(len)))
    return bad(why, "MessageLength is no CAN or CAN FD length (0-8, 12, 16, 20, 24, 32, 48, 64)");
  std::string_view hex = fields[c.message];
  if (hex.size() >= 2 && hex[0] == '0' && (hex[1] == 'x' || hex[1] == 'X')) hex.remove_prefix(2);
  if (hex.size() != 2 * len)
    return bad(why, "Message has not 2 hex digits per byte of MessageLength (spreadsheet-mangled?)");
  if (!parseHexBytes(hex, out.data.data(), 64, &out.dlc)) return bad(why, "Message is not hex");
  out.bus = static_cast<uint8_t>(bus);
  out.id = static_cast<uint32_t>(id);
  out.is_extended = id > 0x7FF;
  *f = out;
  if (stamp_exp10) *stamp_exp10 = exp10;
  return LineParse::kFrame;
}

bool parseLogFormat(const std::string& s, LogFormat* format) {
  if (s == "candump") { *format = LogFormat::kCandump; return true; }
  if (s == "csv") { *format = LogFormat::kCsv; return true; }
  return false;
}

LogFormat guessLogFormat(const std::string& path) {
  const size_t n = path.size();
  if (n >= 4) {
    std::string ext = path.substr(n - 4);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".csv") return LogFormat::kCsv;
  }
  return LogFormat::kCandump;
}

LogFrameSource::LogFrameSource(const std::string& path, LogFormat format)
    : format_(format), name_(path), buf_(new char[kBlockBytes + kMaxLineBytes]) {
  if (path == "-") {
    fd_ = 0;
    name_ = "stdin";
  } else {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("cannot open log '" + path + "': " + std::strerror(errno));
    own_fd_ = true;
  }
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && S_ISDIR(st.st_mode)) {
    if (own_fd_) ::close(fd_);
    throw std::runtime_error("log '" + name_ + "' is a directory, not a log file");
  }
}

LogFrameSource::LogFrameSource(std::istream& in, LogFormat format, std::string name, size_t block_bytes,
                               size_t max_line_bytes)
    : in_(&in),
      format_(format),
      name_(std::move(name)),
      block_bytes_(std::max<size_t>(block_bytes, 1)),
      max_line_bytes_(std::max<size_t>(max_line_bytes, 1)),
      buf_(new char[block_bytes_ + max_line_bytes_]) {}

LogFrameSource::~LogFrameSource() {
  if (own_fd_) ::close(fd_);
}

void LogFrameSource::setStampRange(double min_s, double max_s, std::string reason) {
  min_stamp_s_ = min_s;
  max_stamp_s_ = max_s;
  stamp_reason_ = std::move(reason);
}

// Appends one block, first moving the unread tail (shorter than a line) to the front when a
// block no longer fits behind it. False when nothing more came.
bool LogFrameSource::fill() {
  if (eof_) return false;
  const size_t capacity = block_bytes_ + max_line_bytes_;
  if (capacity - end_ < block_bytes_) {
    std::memmove(buf_.get(), buf_.get() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  const size_t room = capacity - end_;
  size_t got = 0;
  if (in_) {
    in_->read(buf_.get() + end_, static_cast<std::streamsize>(std::min(room, block_bytes_)));
    got = static_cast<size_t>(in_->gcount());
    if (in_->bad()) error_ = "read error on " + name_;
  } else {
    for (;;) {
      const ssize_t n = ::read(fd_, buf_.get() + end_, std::min(room, block_bytes_));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) error_ = "cannot read " + name_ + ": " + std::strerror(errno);
      got = n > 0 ? static_cast<size_t>(n) : 0;
      break;
    }
  }
  if (got == 0) eof_ = true;
  end_ += got;
  return got > 0;
}

LogFrameSource::Next LogFrameSource::nextLine(std::string_view* line) {
  for (;;) {
    char* const b = buf_.get() + begin_;
    const size_t avail = end_ - begin_;
    if (const void* nl = std::memchr(b, '\n', avail)) {
      const size_t len = static_cast<size_t>(static_cast<const char*>(nl) - b);
      *line = std::string_view(b, len);
      begin_ += len + 1;
      return len >= max_line_bytes_ ? Next::kTooLong : Next::kLine;  // the same whatever the block size
    }
    if (avail >= max_line_bytes_) {
      // A line longer than any log line (binary garbage): one bad line, dropped up to its end,
      // so memory stays bounded whatever the input.
      begin_ += max_line_bytes_;
      for (;;) {
        if (const void* nl = std::memchr(buf_.get() + begin_, '\n', end_ - begin_)) {
          begin_ = static_cast<size_t>(static_cast<const char*>(nl) - buf_.get()) + 1;
          break;
        }
        begin_ = end_;
        if (!fill()) break;
      }
      return Next::kTooLong;
    }
    if (!fill()) {
      if (end_ == begin_) return Next::kEnd;
      *line = std::string_view(buf_.get() + begin_, end_ - begin_);  // last line, no newline
      begin_ = end_;
      return Next::kLine;
    }
  }
}

void LogFrameSource::countBad(const std::string& why) {
  if (counters_.bad_lines++ == 0) {
    counters_.first_bad_line = counters_.lines;
    counters_.first_bad_reason = why;
  }
}

ReadStatus LogFrameSource::read(Frame* frame, double /*timeout_s*/) {
  std::string why;
  std::string_view line;
  for (Next n; (n = nextLine(&line)) != Next::kEnd;) {
    ++counters_.lines;
    if (n == Next::kTooLong) {
      countBad("line too long for a log line (not a text log?)");
      continue;
    }
    int exp10 = 0;
    const LineParse r = format_ == LogFormat::kCsv ? parseCsvLine(line, frame, &why, &columns_, &exp10)
                                                   : parseCandumpLine(line, frame, &why, &exp10);
    if (r == LineParse::kFrame) {
      if (!(frame->stamp_s >= min_stamp_s_ && frame->stamp_s <= max_stamp_s_)) {
        countBad(stamp_reason_);
        continue;
      }
      ++counters_.frames;
      if (exp10 < counters_.finest_stamp_exp10) counters_.finest_stamp_exp10 = exp10;
      if (frame->stamp_s == last_stamp_s_) ++counters_.repeated_stamps;
      last_stamp_s_ = frame->stamp_s;
      return ReadStatus::kFrame;
    }
    if (r == LineParse::kSkip) {
      ++counters_.skipped;
      continue;
    }
    countBad(why);
  }
  if (!error_.empty()) return ReadStatus::kError;
  return ReadStatus::kEnd;
}

std::string coarseStampWarning(const LogCounters& c) {
  if (c.frames == 0 || c.finest_stamp_exp10 == LogCounters::kNoStamp) return "";
  if (std::pow(10.0, c.finest_stamp_exp10) <= kCoarseStamp_s * (1 + 1e-9)) return "";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "warning: the stamps are coarser than the bus allows: the finest has a resolution of %g s "
                "(%llu frames on %llu distinct consecutive stamps), but a CAN bus carries a frame every "
                "0.1-0.25 ms; frames between two stamps are not ordered in time (whole-second or "
                "spreadsheet-rounded times?)",
                std::pow(10.0, c.finest_stamp_exp10), static_cast<unsigned long long>(c.frames),
                static_cast<unsigned long long>(c.frames - c.repeated_stamps));
  return buf;
}

std::string LogFrameSource::describe() const {
  return std::string(format_ == LogFormat::kCsv ? "csv" : "candump") + " log " + name_;
}

}  // namespace can_to_ros
