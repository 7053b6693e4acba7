#include "can_to_ros/core/log_sources.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace can_to_ros {
namespace {

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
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

// A finite decimal number (the whole field).
bool parseDouble(std::string_view s, double* out) {
  if (s.empty() || s.size() > 64) return false;
  std::string tmp(s);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(tmp.c_str(), &end);
  if (end != tmp.c_str() + tmp.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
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

// Seconds since the epoch up to the year 5000: anything beyond is a mangled field, not a time.
constexpr double kMaxStamp_s = 1e11;

LineParse bad(std::string* why, const char* reason) {
  if (why) *why = reason;
  return LineParse::kBad;
}

}  // namespace

LineParse parseCandumpLine(std::string_view line, Frame* f, std::string* why) {
  line = trim(line);
  if (line.empty()) return bad(why, "empty line");
  if (line.front() == '#') return LineParse::kSkip;
  if (line.front() != '(') return bad(why, "no (timestamp)");
  const size_t close = line.find(')');
  if (close == std::string_view::npos) return bad(why, "unterminated (timestamp)");
  Frame out;
  if (!parseDouble(line.substr(1, close - 1), &out.stamp_s) || out.stamp_s < 0 || out.stamp_s > kMaxStamp_s)
    return bad(why, "bad timestamp");
  std::string_view rest = trim(line.substr(close + 1));
  const size_t sp = rest.find_first_of(" \t");
  if (sp == std::string_view::npos) return bad(why, "missing interface or frame");
  const std::string_view iface = rest.substr(0, sp);
  std::string_view body = trim(rest.substr(sp));
  // An optional trailing direction token (" R" / " T" of newer can-utils).
  const size_t sp2 = body.find_first_of(" \t");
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

  const size_t hash = body.find('#');
  if (hash == std::string_view::npos) return bad(why, "no # between id and data");
  const std::string_view id = body.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) return bad(why, "id is neither 3 (standard) nor 8 (extended) hex digits");
  if (!parseHexU32(id, &out.id)) return bad(why, "id is not hex");
  if (id.size() == 8) {
    out.is_error = (out.id & 0x20000000u) != 0;  // CAN_ERR_FLAG
    out.is_extended = !out.is_error;
    out.id &= 0x1FFFFFFFu;
  } else if (out.id > 0x7FF) {
    return bad(why, "standard id above 0x7FF");
  }
  std::string_view data = body.substr(hash + 1);
  size_t max_bytes = 8;
  if (!data.empty() && data.front() == '#') {  // CAN FD: ##<flags nibble><data>
    if (data.size() < 2 || hexDigit(data[1]) < 0) return bad(why, "bad CAN FD flags");
    data = data.substr(2);
    max_bytes = 64;
  } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    out.dlc = 0;  // remote frame: no payload
    *f = out;
    return LineParse::kFrame;
  }
  if (!parseHexBytes(data, out.data.data(), max_bytes, &out.dlc))
    return bad(why, "data is not an even number of hex digits within the frame size");
  *f = out;
  return LineParse::kFrame;
}

LineParse parseCsvLine(std::string_view line, Frame* f, std::string* why, CsvColumns* columns) {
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
  if (!parseDouble(fields[c.time], &out.stamp_s) || out.stamp_s < 0 || out.stamp_s > kMaxStamp_s)
    return bad(why, "bad Time");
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
  std::string_view hex = fields[c.message];
  if (hex.size() >= 2 && hex[0] == '0' && (hex[1] == 'x' || hex[1] == 'X')) hex.remove_prefix(2);
  if (hex.size() != 2 * len)
    return bad(why, "Message has not 2 hex digits per byte of MessageLength (spreadsheet-mangled?)");
  if (!parseHexBytes(hex, out.data.data(), 64, &out.dlc)) return bad(why, "Message is not hex");
  out.bus = static_cast<uint8_t>(bus);
  out.id = static_cast<uint32_t>(id);
  out.is_extended = id > 0x7FF;
  *f = out;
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
    : in_(nullptr), format_(format), name_(path) {
  if (path == "-") {
    in_ = &std::cin;
    name_ = "stdin";
  } else {
    auto file = std::make_unique<std::ifstream>(path);
    if (!*file) throw std::runtime_error("cannot open log '" + path + "'");
    owned_ = std::move(file);
    in_ = owned_.get();
  }
}

LogFrameSource::LogFrameSource(std::istream& in, LogFormat format, std::string name)
    : in_(&in), format_(format), name_(std::move(name)) {}

LogFrameSource::~LogFrameSource() = default;

ReadStatus LogFrameSource::read(Frame* frame, double /*timeout_s*/) {
  std::string why;
  while (std::getline(*in_, line_)) {
    ++counters_.lines;
    const LineParse r = format_ == LogFormat::kCsv ? parseCsvLine(line_, frame, &why, &columns_)
                                                   : parseCandumpLine(line_, frame, &why);
    if (r == LineParse::kFrame) {
      ++counters_.frames;
      return ReadStatus::kFrame;
    }
    if (r == LineParse::kSkip) {
      ++counters_.skipped;
      continue;
    }
    if (counters_.bad_lines++ == 0) {
      counters_.first_bad_line = counters_.lines;
      counters_.first_bad_reason = why;
    }
  }
  if (in_->bad()) return ReadStatus::kError;
  return ReadStatus::kEnd;
}

std::string LogFrameSource::describe() const {
  return std::string(format_ == LogFormat::kCsv ? "csv" : "candump") + " log " + name_;
}

}  // namespace can_to_ros
