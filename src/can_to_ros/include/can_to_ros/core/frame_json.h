// can_decode's JSON line per frame, formatted straight into a large output block: no allocation
// per frame, numbers by std::to_chars (the shortest decimal that reads back to the same double),
// per-signal rounding factors computed once per DBC. ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "can_to_ros/core/codec_registry.h"

namespace can_to_ros {

// Writes a file descriptor in blocks of `block_bytes` (stdout: one write(2) per megabyte).
class BlockWriter {
 public:
  explicit BlockWriter(int fd, size_t block_bytes = 1 << 20);
  ~BlockWriter();  // flushes
  BlockWriter(const BlockWriter&) = delete;
  BlockWriter& operator=(const BlockWriter&) = delete;
  // Room for n bytes; write them, then commit(the end of what was written).
  char* reserve(size_t n) {
    if (cap_ - len_ < n) {
      flush();
      if (n > cap_) buf_.resize(cap_ = n);  // a larger line than a block: the block grows
    }
    return buf_.data() + len_;
  }
  void commit(const char* end) { len_ = static_cast<size_t>(end - buf_.data()); }
  bool flush();  // false (and error() says why) when the descriptor refused the data
  const std::string& error() const { return error_; }

 private:
  int fd_;
  std::vector<char> buf_;
  size_t len_ = 0, cap_;
  std::string error_;
};

// Appends the shortest decimal that reads back to v, laid out as nlohmann::json prints doubles
// (fixed notation with ".0" for whole numbers up to 1e15, exponent beyond, "null" for nan/inf).
char* writeJsonDouble(char* p, double v);
// The same digits, faster for a value that is a decimal of `decimals` places (a rounded signal,
// a stamp in microseconds): its digits are then an integer's. Any other value takes the general path.
char* writeJsonDouble(char* p, double v, int decimals);

// One frame as a JSON object: t, bus, id, extended, name (null if unknown), signals (name ->
// physical value; {} unless the frame decoded), checksum_ok (null when the message has no checksum
// or the id is unknown), plus "error" ("bad_length", "bad_checksum", "unknown_id", "error_frame")
// when it did not decode. Scaled values are rounded to the decimals of their scale.
class FrameJsonWriter {
 public:
  explicit FrameJsonWriter(const CompiledDbc& dbc);
  // The most bytes write() can produce for this frame, and for any frame.
  size_t bound(const Frame& frame) const;
  size_t maxBound() const { return max_bound_; }
  // Writes the object (no newline) at p and returns its end. *status: the decode status
  // (kUnknownId for error frames, which have no message).
  char* write(const Frame& frame, char* p, codec::DecodeStatus* status) const;

 private:
  enum class Kind : uint8_t { kUnsigned, kSigned, kRounded, kDouble };
  struct SignalFormat {
    std::string key;  // "NAME":
    Kind kind;
    double factor;  // 10^decimals for kRounded
    int decimals;
  };
  struct MessageFormat {
    std::string head;  // "name":"NAME","signals":{
    std::vector<SignalFormat> signals;
    size_t bound;
  };
  const codec::MessageInfo* find(const Frame& frame) const;

  const CompiledDbc& dbc_;
  std::vector<MessageFormat> formats_;  // by index in dbc_.messages
  std::vector<int16_t> standard_;       // standard id -> index in dbc_.messages, -1 if none
  mutable std::vector<codec::SignalValue> values_;
  size_t max_bound_ = 0;
};

}  // namespace can_to_ros
