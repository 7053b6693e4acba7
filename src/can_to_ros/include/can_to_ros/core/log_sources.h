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
  kFrame,  // *frame holds the line's frame
  kSkip,   // a comment or the CSV header: not a frame, not an error
  kBad,    // a line that should have been a frame and is not; *why says why
};

// One candump line: `(1602701234.123456) can1 18F#0011223344556677`, extended ids with 8 hex
// digits, `ID#R` remote frames (dlc 0), CAN FD `ID##<flags><data>`, an optional trailing
// direction token. The bus is the interface's trailing number (can1 -> 1).
LineParse parseCandumpLine(std::string_view line, Frame* frame, std::string* why);

// Where the CSV's columns are: libpanda's order by default; a header row names them (any order,
// extra columns allowed, as pandas-based tools write them).
struct CsvColumns {
  int time = 0, bus = 1, id = 2, message = 3, length = 4;
  int count = 5;  // columns a row must have
};

// One libpanda/strym CSV row: Time (s), Bus, MessageID (decimal, or hex with 0x), Message (hex, 2
// digits per byte, optional 0x), MessageLength (bytes). The hex must have exactly 2 * MessageLength
// digits: a field a spreadsheet has turned into a number (leading zeros lost, `5.90E+90`) is a bad
// line. A header row (a first field that is a column name) gives kSkip and, with `columns`, sets
// them; a header lacking one of the five names is kBad.
LineParse parseCsvLine(std::string_view line, Frame* frame, std::string* why,
                       CsvColumns* columns = nullptr);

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
};

// Reads a log line by line from a stream it owns (a file, or std::cin for "-").
class LogFrameSource : public FrameSource {
 public:
  // Opens `path` ("-": standard input). Throws std::runtime_error when it cannot be opened.
  LogFrameSource(const std::string& path, LogFormat format);
  // Reads from a stream the caller keeps alive.
  LogFrameSource(std::istream& in, LogFormat format, std::string name);
  ~LogFrameSource() override;

  ReadStatus read(Frame* frame, double timeout_s) override;
  std::string describe() const override;
  const LogCounters& counters() const { return counters_; }

 private:
  std::unique_ptr<std::istream> owned_;
  std::istream* in_;
  LogFormat format_;
  std::string name_;
  LogCounters counters_;
  CsvColumns columns_;
  std::string line_;
};

}  // namespace can_to_ros
