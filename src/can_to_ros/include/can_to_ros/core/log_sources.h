// Frame sources reading recorded drives: candump logs (`(ts) iface ID#DATA`, as `candump -L`
// writes them) and libpanda/strym CSV (`Time,Bus,MessageID,Message,MessageLength`). ROS-free.
// A bad line (empty, truncated, garbage, spreadsheet-mangled) is counted and skipped; the
// rest of the log is still read.
#pragma once

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

#include "can_to_ros/core/frame.h"

namespace can_to_ros {

enum class LineParse {
  kFrame,  // *frame holds the line's frame (otherwise *frame may have been changed)
  kSkip,   // a comment or the CSV header: not a frame, not an error
  kBad,    // a line that should have been a frame and is not; *why says why
};

// One candump line: `(1602701234.123456) can1 18F#0011223344556677`, extended ids with 8 hex
// digits, `ID#R` remote frames (dlc 0), CAN FD `ID##<flags><data>` (0-8, 12, 16, 20, 24, 32, 48
// or 64 bytes), an optional trailing direction token. The bus is the interface's trailing number
// (can1 -> 1). An 8-digit id is extended (`000000B4` is not `0B4`) or, with 0x20000000 set, an
// error frame; the RTR (0x40000000) and EFF (0x80000000) flag bits never appear in a candump id,
// so an id with them is a bad line. The time is a plain decimal (no hex, no sign, no inf/nan);
// an exponent-notation time rounded to coarser than kMaxExponentRounding_s is a bad line.
// With stamp_exp10, a frame's time resolution as a power of ten (see LogCounters).
LineParse parseCandumpLine(std::string_view line, Frame* frame, std::string* why, int* stamp_exp10 = nullptr);

// A time field `1.58077E+09` (a spreadsheet's rounding of 1580770000.123) has lost more than this.
constexpr double kMaxExponentRounding_s = 1e-3;
// A log whose finest stamp is coarser than this cannot order the bus's frames: a 500 kbit/s CAN
// bus carries a frame every 0.1-0.25 ms, so frames a millisecond or more apart share a stamp.
constexpr double kCoarseStamp_s = 1e-3;

// Payload lengths a frame can have: classic CAN 0-8 bytes, CAN FD also 12, 16, 20, 24, 32, 48, 64.
bool isCanLength(unsigned n);

// Where the CSV's columns are: libpanda's order by default; a header row names them (any order,
// extra columns allowed, as pandas-based tools write them).
struct CsvColumns {
  int time = 0, bus = 1, id = 2, message = 3, length = 4;
  int count = 5;  // columns a row must have
};

// One libpanda/strym CSV row: Time (s, as candump's), Bus, MessageID (decimal, or hex with 0x),
// Message (hex, 2 digits per byte, optional 0x), MessageLength (bytes, a CAN or CAN FD length). The hex must have exactly 2 * MessageLength
// digits: a field a spreadsheet has turned into a number (leading zeros lost, `5.90E+90`) is a bad
// line. A header row (a first field that is a column name) gives kSkip and, with `columns`, sets
// them; a header lacking one of the five names is kBad.
LineParse parseCsvLine(std::string_view line, Frame* frame, std::string* why,
                       CsvColumns* columns = nullptr, int* stamp_exp10 = nullptr);

enum class LogFormat { kCandump, kCsv };
// "candump" / "csv"; false for anything else.
bool parseLogFormat(const std::string& s, LogFormat* format);
// From the file name: *.csv is CSV, anything else candump.
LogFormat guessLogFormat(const std::string& path);

struct LogCounters {
  uint64_t lines = 0;      // lines read
  uint64_t frames = 0;     // frames returned
  uint64_t skipped = 0;    // header and comment lines
  uint64_t bad_lines = 0;  // lines that should have been frames and were not
  uint64_t first_bad_line = 0;  // line number of the first bad line (1-based), 0 if none
  std::string first_bad_reason;
  // The finest stamp resolution seen, as a power of ten from the time fields' text ("12.25" -> -2,
  // "1580770000" -> 0, "1.58077E+09" -> 4); kNoStamp before the first frame.
  static constexpr int kNoStamp = 1000;
  int finest_stamp_exp10 = kNoStamp;
  uint64_t repeated_stamps = 0;  // frames stamped exactly as the frame before them
};

// The warning to print when the log's stamps are coarser than the bus allows
// (finest resolution above kCoarseStamp_s), or "" when they are fine.
std::string coarseStampWarning(const LogCounters& counters);

// Reads a log line by line, in large blocks (a file, standard input or a stream).
class LogFrameSource : public FrameSource {
 public:
  static constexpr size_t kBlockBytes = 1 << 20;    // read size
  static constexpr size_t kMaxLineBytes = 1 << 16;  // a longer line is one bad line

  // Opens `path` ("-": standard input). Throws std::runtime_error when it cannot be opened or is
  // a directory.
  LogFrameSource(const std::string& path, LogFormat format);
  // Reads from a stream the caller keeps alive, in blocks of block_bytes (tests and fuzzers use
  // small ones to cross every line boundary); a line longer than max_line_bytes is one bad line.
  LogFrameSource(std::istream& in, LogFormat format, std::string name, size_t block_bytes = kBlockBytes,
                 size_t max_line_bytes = kMaxLineBytes);
  ~LogFrameSource() override;
  LogFrameSource(const LogFrameSource&) = delete;
  LogFrameSource& operator=(const LogFrameSource&) = delete;

  ReadStatus read(Frame* frame, double timeout_s) override;
  std::string describe() const override;
  const LogCounters& counters() const { return counters_; }
  // Why read() returned kError ("" otherwise).
  const std::string& error() const { return error_; }
  // Frames stamped outside [min_s, max_s] become bad lines with this reason (a bag cannot hold them).
  void setStampRange(double min_s, double max_s, std::string reason);


 private:
  enum class Next { kLine, kTooLong, kEnd };
  Next nextLine(std::string_view* line);  // kEnd at the end of the input or on a read error
  bool fill();
  void countBad(const std::string& why);

  int fd_ = -1;       // a file or standard input, read with read(2) ...
  bool own_fd_ = false;
  std::istream* in_ = nullptr;  // ... or a stream
  LogFormat format_;
  std::string name_;
  LogCounters counters_;
  CsvColumns columns_;
  size_t block_bytes_ = kBlockBytes, max_line_bytes_ = kMaxLineBytes;
  std::unique_ptr<char[]> buf_;
  size_t begin_ = 0, end_ = 0;  // unread bytes: buf_[begin_, end_)
  bool eof_ = false;
  std::string error_;
  double min_stamp_s_ = -1.0, max_stamp_s_ = 1e300;
  std::string stamp_reason_;
  double last_stamp_s_ = -1.0;
};

}  // namespace can_to_ros
