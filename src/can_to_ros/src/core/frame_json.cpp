#include "can_to_ros/core/frame_json.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace can_to_ros {
namespace {

// Decimal places that represent every value of a scaled signal exactly (0.01 -> 2), so the
// JSON shows 72.4 and not 72.40000000000001. At most 12; more means print as computed.
int decimalsOf(double scale, double offset) {
  for (int d = 0; d <= 12; ++d) {
    const double p = std::pow(10.0, d);
    auto exact = [p](double x) { return std::fabs(x * p - std::round(x * p)) < 1e-6 * std::max(1.0, std::fabs(x * p)) * 1e-3; };
    if (exact(scale) && exact(offset)) return d;
  }
  return -1;
}

// A JSON string literal, escaped as nlohmann::json escapes (short forms, \u00XX for the rest).
std::string jsonString(const char* s) {
  std::string out = "\"";
  for (const char* c = s; *c; ++c) {
    const unsigned char u = static_cast<unsigned char>(*c);
    switch (u) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (u < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", u);
          out += b;
        } else {
          out += *c;
        }
    }
  }
  return out + "\"";
}

template <size_t N>
inline char* put(char* p, const char (&lit)[N]) {
  std::memcpy(p, lit, N - 1);
  return p + N - 1;
}
inline char* put(char* p, const std::string& s) {
  std::memcpy(p, s.data(), s.size());
  return p + s.size();
}
template <class Int>
inline char* putInt(char* p, Int v) {
  return std::to_chars(p, p + 24, v).ptr;
}

constexpr size_t kNumberBytes = 32;  // the longest number writeJsonDouble / to_chars writes is 25

}  // namespace

BlockWriter::BlockWriter(int fd, size_t block_bytes) : fd_(fd), buf_(block_bytes), cap_(block_bytes) {}

BlockWriter::~BlockWriter() { flush(); }

bool BlockWriter::flush() {
  size_t off = 0;
  while (off < len_ && error_.empty()) {
    const ssize_t n = ::write(fd_, buf_.data() + off, len_ - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = std::strerror(n < 0 ? errno : EIO);
      break;
    }
    off += static_cast<size_t>(n);
  }
  len_ = 0;
  return error_.empty();
}

namespace {

// nlohmann::json's layout of a double's shortest digits (format_buffer with min_exp -4 and
// max_exp 15): `point` is the decimal point's position relative to the first of the k digits.
char* layoutDigits(char* p, const char* digits, int k, int point) {
  const int n = point;
  if (k <= n && n <= 15) {  // digits000.0
    std::memcpy(p, digits, k);
    std::memset(p + k, '0', n - k);
    p += n;
    return put(p, ".0");
  }
  if (0 < n && n <= 15) {  // dig.its
    std::memcpy(p, digits, n);
    p[n] = '.';
    std::memcpy(p + n + 1, digits + n, k - n);
    return p + k + 1;
  }
  if (-4 < n && n <= 0) {  // 0.000digits
    *p++ = '0';
    *p++ = '.';
    std::memset(p, '0', -n);
    p += -n;
    std::memcpy(p, digits, k);
    return p + k;
  }
  *p++ = digits[0];  // d.igitse+XX (at least two exponent digits, as printf's %g)
  if (k > 1) {
    *p++ = '.';
    std::memcpy(p, digits + 1, k - 1);
    p += k - 1;
  }
  *p++ = 'e';
  int e = n - 1;
  *p++ = e < 0 ? '-' : '+';
  if (e < 0) e = -e;
  if (e < 10) *p++ = '0';
  return putInt(p, e);
}

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12};

}  // namespace

char* writeJsonDouble(char* p, double v) {
  if (!std::isfinite(v)) return put(p, "null");
  if (std::signbit(v)) {
    *p++ = '-';
    v = -v;
  }
  if (v == 0) return put(p, "0.0");
  // Shortest round-trip digits in scientific form: d[.ddd]e±XX.
  char sci[32];
  char* const end = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific).ptr;
  char digits[20];
  int k = 0;
  const char* c = sci;
  for (; c < end && *c != 'e'; ++c)
    if (*c != '.') digits[k++] = *c;
  int x = 0;
  std::from_chars(c + 1 + (c[1] == '+'), end, x);
  return layoutDigits(p, digits, k, x + 1);
}

char* writeJsonDouble(char* p, double v, int decimals) {
  // The decimal D = n / 10^decimals is the shortest representation of v when it reads back to v
  // (the division of two exact doubles is correctly rounded) and its grid is coarser than two
  // ulps: every decimal with fewer digits then lies at least 10^-decimals away, outside v's
  // rounding interval. Then the digits are an integer's, without the general shortest search.
  const double a = std::fabs(v);
  if (decimals >= 0 && decimals <= 12 && std::isfinite(v) && a != 0) {
    const double n = std::nearbyint(a * kPow10[decimals]);
    if (n < 9007199254740992.0 && n / kPow10[decimals] == a &&
        1.0 / kPow10[decimals] > 2 * (std::nextafter(a, HUGE_VAL) - a)) {
      char digits[24];
      const int len = static_cast<int>(std::to_chars(digits, digits + sizeof digits, static_cast<uint64_t>(n)).ptr - digits);
      int k = len, d = decimals;
      while (k > 1 && d > 0 && digits[k - 1] == '0') --k, --d;  // 72.40 -> 72.4
      if (std::signbit(v)) *p++ = '-';
      return layoutDigits(p, digits, k, len - decimals);
    }
  }
  return writeJsonDouble(p, v);
}

constexpr size_t kFixedBytes = 200;  // t, bus, id, extended, checksum_ok, error and punctuation

FrameJsonWriter::FrameJsonWriter(const CompiledDbc& dbc) : dbc_(dbc), max_bound_(kFixedBytes) {
  size_t most = 0;
  for (int m = 0; m < dbc.message_count; ++m) {
    const codec::MessageInfo& info = dbc.messages[m];
    MessageFormat f;
    f.head = "\"name\":" + jsonString(info.name) + ",\"signals\":{";
    f.bound = f.head.size();
    for (uint16_t i = 0; i < info.n_signals; ++i) {
      const codec::SignalInfo& s = info.signals[i];
      SignalFormat sf;
      sf.key = jsonString(s.name) + ":";
      sf.factor = 1;
      sf.decimals = -1;
      if (s.is_integer && !s.is_float) {
        sf.kind = (!s.is_signed && s.length == 64 && s.offset >= 0) ? Kind::kUnsigned : Kind::kSigned;
      } else {
        const int d = decimalsOf(s.scale, s.offset);
        sf.kind = d >= 0 ? Kind::kRounded : Kind::kDouble;
        sf.decimals = d;
        if (d >= 0) sf.factor = std::pow(10.0, d);
      }
      f.bound += sf.key.size() + kNumberBytes + 1;
      f.signals.push_back(std::move(sf));
    }
    most = std::max<size_t>(most, info.n_signals);
    max_bound_ = std::max(max_bound_, kFixedBytes + f.bound);
    formats_.push_back(std::move(f));
  }
  values_.resize(std::max<size_t>(most, 1));
  standard_.assign(0x800, -1);
  for (int m = 0; m < dbc.message_count; ++m)
    if (!dbc.messages[m].is_extended && dbc.messages[m].id < 0x800) standard_[dbc.messages[m].id] = static_cast<int16_t>(m);
}

const codec::MessageInfo* FrameJsonWriter::find(const Frame& frame) const {
  if (frame.is_error) return nullptr;
  if (!frame.is_extended) {
    if (frame.id >= 0x800) return nullptr;
    const int16_t m = standard_[frame.id];
    return m < 0 ? nullptr : &dbc_.messages[m];
  }
  return dbc_.find(frame.id, true);
}

size_t FrameJsonWriter::bound(const Frame& frame) const {
  const codec::MessageInfo* info = find(frame);
  return kFixedBytes + (info ? formats_[info - dbc_.messages].bound : 0);
}

char* FrameJsonWriter::write(const Frame& frame, char* p, codec::DecodeStatus* status) const {
  p = put(p, "{\"t\":");
  p = writeJsonDouble(p, frame.stamp_s, 6);  // logs stamp in microseconds (others take the general path)
  p = put(p, ",\"bus\":");
  p = putInt(p, static_cast<unsigned>(frame.bus));
  p = put(p, ",\"id\":");
  p = putInt(p, frame.id);
  p = frame.is_extended ? put(p, ",\"extended\":true,") : put(p, ",\"extended\":false,");
  const codec::MessageInfo* info = find(frame);
  codec::DecodeStatus st = codec::DecodeStatus::kUnknownId;
  if (!info) {
    p = put(p, "\"name\":null,\"signals\":{");
  } else {
    const MessageFormat& mf = formats_[info - dbc_.messages];
    p = put(p, mf.head);
    st = info->decode(frame.data.data(), frame.dlc, values_.data());
    if (st == codec::DecodeStatus::kOk) {
      bool first = true;
      for (uint16_t i = 0; i < info->n_signals; ++i) {
        const codec::SignalValue& v = values_[i];
        if (!v.present) continue;
        const SignalFormat& sf = mf.signals[i];
        if (!first) *p++ = ',';
        first = false;
        p = put(p, sf.key);
        switch (sf.kind) {
          case Kind::kUnsigned: p = putInt(p, static_cast<uint64_t>(v.ivalue)); break;
          case Kind::kSigned: p = putInt(p, v.ivalue); break;
          case Kind::kRounded: p = writeJsonDouble(p, std::round(v.value * sf.factor) / sf.factor, sf.decimals); break;
          case Kind::kDouble: p = writeJsonDouble(p, v.value); break;
        }
      }
    }
  }
  p = put(p, "},\"checksum_ok\":");
  if (!info || !info->has_checksum) {
    p = put(p, "null");
  } else {
    // decode() checked the length, then the checksum: kOk means both held.
    p = st == codec::DecodeStatus::kOk ? put(p, "true") : put(p, "false");
  }
  if (frame.is_error) {
    p = put(p, ",\"error\":\"error_frame\"");
  } else if (st != codec::DecodeStatus::kOk) {
    p = put(p, ",\"error\":\"");
    const char* name = codec::toString(st);
    const size_t n = std::strlen(name);
    std::memcpy(p, name, n);
    p += n;
    *p++ = '"';
  }
  *p++ = '}';
  *status = st;
  return p;
}

codec::DecodeStatus frameToJson(const CompiledDbc& dbc, const Frame& frame, std::string* json) {
  // One writer per DBC and thread, built on first use.
  thread_local const CompiledDbc* cached_dbc = nullptr;
  thread_local std::unique_ptr<FrameJsonWriter> writer;
  if (cached_dbc != &dbc) {
    writer = std::make_unique<FrameJsonWriter>(dbc);
    cached_dbc = &dbc;
  }
  json->resize(writer->bound(frame));
  codec::DecodeStatus st;
  char* end = writer->write(frame, json->data(), &st);
  json->resize(static_cast<size_t>(end - json->data()));
  return st;
}

}  // namespace can_to_ros
