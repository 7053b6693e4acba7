// The small runtime every generated codec (scripts/generate_codec.py) uses: bit access in
// DBC numbering, the Toyota checksum and the descriptor types of the generic (name -> value)
// interface. ROS-free, header-only.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace can_to_ros {
namespace codec {

enum class DecodeStatus : uint8_t {
  kOk,
  kBadLength,    // the frame's length is not the DBC's length for that id
  kBadChecksum,  // the message carries a Toyota CHECKSUM and it does not match
  kUnknownId,    // the id is not in the DBC
};

inline const char* toString(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kBadLength: return "bad_length";
    case DecodeStatus::kBadChecksum: return "bad_checksum";
    case DecodeStatus::kUnknownId: return "unknown_id";
  }
  return "?";
}

// Toyota checksum (last byte): (len + (id & 0xFF) + (id >> 8) + sum(data[0..len-2])) & 0xFF.
inline uint8_t toyotaChecksum(uint32_t id, const uint8_t* data, uint8_t len) {
  uint32_t sum = len + (id & 0xFFu) + ((id >> 8) & 0xFFu);
  for (uint8_t i = 0; i + 1 < len; ++i) sum += data[i];
  return static_cast<uint8_t>(sum & 0xFFu);
}

// The first eight bytes as big-endian (byte 0 in bits 63..56) and little-endian words, zero
// beyond len. Motorola signals are one shift and mask of the first, Intel of the second.
inline uint64_t loadBe64(const uint8_t* data, uint8_t len) {
  uint64_t w = 0;
  for (uint8_t i = 0; i < 8; ++i) w = (w << 8) | (i < len ? data[i] : 0u);
  return w;
}
inline uint64_t loadLe64(const uint8_t* data, uint8_t len) {
  uint64_t w = 0;
  for (int i = 7; i >= 0; --i) w = (w << 8) | (i < len ? data[i] : 0u);
  return w;
}
inline void storeBe64(uint64_t w, uint8_t* data, uint8_t len) {
  for (uint8_t i = 0; i < len && i < 8; ++i) data[i] = static_cast<uint8_t>(w >> (56 - 8 * i));
}
inline void storeLe64(uint64_t w, uint8_t* data, uint8_t len) {
  for (uint8_t i = 0; i < len && i < 8; ++i) data[i] = static_cast<uint8_t>(w >> (8 * i));
}

// Bit-by-bit access for frames longer than 8 bytes (CAN FD). `start` is the DBC start bit:
// the LSB for Intel, the MSB in sawtooth numbering for Motorola.
inline uint64_t getBits(const uint8_t* data, int start, int length, bool motorola) {
  uint64_t v = 0;
  if (motorola) {
    int pos = (start / 8) * 8 + (7 - start % 8);  // linear position counting from byte 0's MSB
    for (int i = 0; i < length; ++i, ++pos) {
      int byte = pos / 8, bit = 7 - pos % 8;
      v = (v << 1) | ((data[byte] >> bit) & 1u);
    }
  } else {
    for (int i = length - 1; i >= 0; --i) {
      int p = start + i;
      v = (v << 1) | ((data[p / 8] >> (p % 8)) & 1u);
    }
  }
  return v;
}
inline void setBits(uint8_t* data, int start, int length, bool motorola, uint64_t v) {
  if (motorola) {
    int pos = (start / 8) * 8 + (7 - start % 8) + length - 1;  // LSB first
    for (int i = 0; i < length; ++i, --pos) {
      int byte = pos / 8, bit = 7 - pos % 8;
      data[byte] = static_cast<uint8_t>((data[byte] & ~(1u << bit)) | (((v >> i) & 1u) << bit));
    }
  } else {
    for (int i = 0; i < length; ++i) {
      int p = start + i;
      data[p / 8] = static_cast<uint8_t>((data[p / 8] & ~(1u << (p % 8))) | (((v >> i) & 1u) << (p % 8)));
    }
  }
}

// Two's complement of the low `length` bits, without implementation-defined shifts.
inline int64_t signExtend(uint64_t raw, int length) {
  if (length >= 64) return static_cast<int64_t>(raw);
  const uint64_t sign = uint64_t{1} << (length - 1);
  return static_cast<int64_t>(raw ^ sign) - static_cast<int64_t>(sign);
}

inline float bitsToFloat(uint64_t raw) {
  uint32_t u = static_cast<uint32_t>(raw);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
inline double bitsToDouble(uint64_t raw) {
  double d;
  std::memcpy(&d, &raw, sizeof d);
  return d;
}
inline uint64_t floatToBits(double v) {
  float f = static_cast<float>(v);
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
inline uint64_t doubleToBits(double v) {
  uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

// Physical -> raw for a scaled integer signal: round to nearest, saturate at the field's range.
// Returns false (and writes the nearest representable raw, 0 for NaN) when it had to saturate.
inline bool physToRawSigned(double phys, double scale, double offset, int length, uint64_t* raw) {
  const double lo = length >= 64 ? -9223372036854775808.0 : -std::ldexp(1.0, length - 1);
  const double hi = length >= 64 ? 9223372036854775807.0 : std::ldexp(1.0, length - 1) - 1.0;
  double r = std::nearbyint((phys - offset) / scale);
  bool ok = true;
  if (!(r == r)) { r = 0; ok = false; }
  if (r < lo) { r = lo; ok = false; }
  if (r > hi) { r = hi; ok = false; }
  const int64_t s = r >= 9223372036854775807.0 ? INT64_MAX : static_cast<int64_t>(r);
  *raw = static_cast<uint64_t>(s) & (length >= 64 ? ~uint64_t{0} : ((uint64_t{1} << length) - 1));
  return ok;
}
inline bool physToRawUnsigned(double phys, double scale, double offset, int length, uint64_t* raw) {
  const double hi = length >= 64 ? 18446744073709551615.0 : std::ldexp(1.0, length) - 1.0;
  double r = std::nearbyint((phys - offset) / scale);
  bool ok = true;
  if (!(r == r)) { r = 0; ok = false; }
  if (r < 0) { r = 0; ok = false; }
  if (r > hi) { r = hi; ok = false; }
  *raw = r >= 18446744073709551615.0 ? ~uint64_t{0} : static_cast<uint64_t>(r);
  return ok;
}
// Integer signals (integer scale and offset) keep exact 64-bit arithmetic.
inline bool intToRaw(int64_t phys, int64_t scale, int64_t offset, int length, bool is_signed,
                     uint64_t* raw) {
  // (phys - offset) / scale, rounded to nearest, computed in long double to avoid overflow.
  long double q = (static_cast<long double>(phys) - offset) / scale;
  long double r = std::nearbyint(q);
  long double lo = is_signed ? (length >= 64 ? -9223372036854775808.0L : -std::ldexp(1.0L, length - 1)) : 0.0L;
  long double hi = is_signed ? (length >= 64 ? 9223372036854775807.0L : std::ldexp(1.0L, length - 1) - 1)
                             : (length >= 64 ? 18446744073709551615.0L : std::ldexp(1.0L, length) - 1);
  bool ok = true;
  if (r < lo) { r = lo; ok = false; }
  if (r > hi) { r = hi; ok = false; }
  const uint64_t mask = length >= 64 ? ~uint64_t{0} : ((uint64_t{1} << length) - 1);
  if (is_signed) *raw = static_cast<uint64_t>(static_cast<int64_t>(r)) & mask;
  else *raw = static_cast<uint64_t>(r) & mask;
  return ok;
}

// Generic (by name) view of a generated codec, for the tools and the differential test.
struct SignalInfo {
  const char* name;
  const char* unit;
  uint16_t start_bit;  // DBC start bit
  uint8_t length;
  bool motorola;
  bool is_signed;
  bool is_float;
  bool is_integer;  // integer scale and offset: the value is exact in `ivalue`
  double scale, offset, minimum, maximum;
  int16_t multiplexer;  // index of the multiplexer signal this one depends on, -1 if none
  bool is_multiplexer;
};

// One decoded signal. `present` is false for multiplexed signals the frame does not carry.
struct SignalValue {
  double value = 0.0;  // physical value
  int64_t ivalue = 0;  // exact physical value of an integer signal (bit pattern for uint64)
  bool present = false;
};

struct MessageInfo {
  uint32_t id;
  bool is_extended;
  const char* name;
  uint8_t length;
  bool has_checksum;  // a Toyota CHECKSUM in the last byte
  const SignalInfo* signals;
  uint16_t n_signals;
  // Decodes every signal (values[n_signals]); checks length and checksum first.
  DecodeStatus (*decode)(const uint8_t* data, uint8_t len, SignalValue* values);
  // Encodes values[n_signals] (only the present ones are used; multiplexed signals are encoded
  // when their multiplexer value selects them) into data[length] and computes the checksum.
  // Returns false when a value had to be saturated to fit.
  bool (*encode)(const SignalValue* values, uint8_t* data);
};

}  // namespace codec
}  // namespace can_to_ros
