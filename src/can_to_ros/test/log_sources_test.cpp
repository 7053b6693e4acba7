// The candump and CSV parsers, every bad-input case of the issue, and the log source's counting.
#include <gtest/gtest.h>

#include <sstream>

#include "can_to_ros/core/log_sources.h"
#include "can_to_ros/core/queue_source.h"
#include "can_to_ros/core/replay_pacer.h"

using namespace can_to_ros;

TEST(CandumpLine, StandardFrame) {
  Frame f;
  std::string why;
  ASSERT_EQ(parseCandumpLine("(1602701234.123456) can1 18F#0011223344556677", &f, &why), LineParse::kFrame);
  EXPECT_DOUBLE_EQ(f.stamp_s, 1602701234.123456);
  EXPECT_EQ(f.bus, 1);
  EXPECT_EQ(f.id, 0x18Fu);
  EXPECT_FALSE(f.is_extended);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[0], 0x00);
  EXPECT_EQ(f.data[7], 0x77);
}

TEST(CandumpLine, ExtendedShortRemoteFdAndDirection) {
  Frame f;
  ASSERT_EQ(parseCandumpLine("(1.5) vcan0 18DAF110#0201", &f, nullptr), LineParse::kFrame);
  EXPECT_TRUE(f.is_extended);
  EXPECT_EQ(f.id, 0x18DAF110u);
  EXPECT_EQ(f.dlc, 2);
  ASSERT_EQ(parseCandumpLine("(2.0) can0 343#R", &f, nullptr), LineParse::kFrame);
  EXPECT_EQ(f.dlc, 0);
  ASSERT_EQ(parseCandumpLine("(2.0) can0 343##1" + std::string(24, 'A'), &f, nullptr), LineParse::kFrame);
  EXPECT_EQ(f.dlc, 12);
  ASSERT_EQ(parseCandumpLine("(2.0) can0 0B4#00 T", &f, nullptr), LineParse::kFrame);
  ASSERT_EQ(parseCandumpLine("(3.0) can0 20000004#0004000000000000", &f, nullptr), LineParse::kFrame);
  EXPECT_TRUE(f.is_error);
  EXPECT_EQ(parseCandumpLine("# a comment", &f, nullptr), LineParse::kSkip);
}

TEST(CandumpLine, BadLines) {
  Frame f;
  std::string why;
  const char* bad[] = {
      "",                                        // empty line
      "   ",                                     // blank
      "(1602701234.1) can0",                     // truncated: no frame
      "(1602701234.1) can0 0B4#00112233445566",  // 7 bytes: a valid (short) frame
  };
  EXPECT_EQ(parseCandumpLine(bad[0], &f, &why), LineParse::kBad);
  EXPECT_EQ(why, "empty line");
  EXPECT_EQ(parseCandumpLine(bad[1], &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine(bad[2], &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine(bad[3], &f, &why), LineParse::kFrame);  // 7 bytes is a valid frame
  EXPECT_EQ(parseCandumpLine("(1602701234.1) can0 B4#0011", &f, &why), LineParse::kBad);  // id lost its zero
  EXPECT_EQ(parseCandumpLine("(1602701234.1) can0 0B4#011", &f, &why), LineParse::kBad);  // odd hex
  EXPECT_EQ(parseCandumpLine("(1602701234.1) can0 0B4#001122334455667788", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine("(5.90E+90) can0 0B4#00", &f, &why), LineParse::kBad);  // no plausible time
  EXPECT_EQ(parseCandumpLine("(abc) can0 0B4#00", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine("(1.0 can0 0B4#00", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine("(1.0) can0 0B4-00", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine("(1.0) can0 0G4#00", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine("(1.0) can0 FFF#00", &f, &why), LineParse::kBad);  // > 0x7FF
  EXPECT_EQ(parseCandumpLine("(1.0) can0 0B4#00 junk", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCandumpLine("1.0 can0 0B4#00", &f, &why), LineParse::kBad);
}

TEST(CsvLine, GoodRowAndHeader) {
  Frame f;
  EXPECT_EQ(parseCsvLine("Time,Bus,MessageID,Message,MessageLength", &f, nullptr), LineParse::kSkip);
  ASSERT_EQ(parseCsvLine("1602701234.250000,1,384,0740000fce0f9c100,8", &f, nullptr), LineParse::kBad);
  ASSERT_EQ(parseCsvLine("1602701234.250000,1,384,074000fce0f9c100,8", &f, nullptr), LineParse::kFrame);
  EXPECT_EQ(f.bus, 1);
  EXPECT_EQ(f.id, 384u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[1], 0x40);
  ASSERT_EQ(parseCsvLine("1.0,0,180,0x00000000001c4800,8\r", &f, nullptr), LineParse::kFrame);
  EXPECT_EQ(f.data[5], 0x1C);
}

TEST(CsvLine, SpreadsheetMangledAndGarbage) {
  Frame f;
  std::string why;
  // leading zeros lost: 16 digits became 14
  EXPECT_EQ(parseCsvLine("1.0,0,180,000000001c4800,8", &f, &why), LineParse::kBad);
  EXPECT_NE(why.find("spreadsheet"), std::string::npos);
  // a hex field a spreadsheet read as a number
  EXPECT_EQ(parseCsvLine("1.0,0,180,5.90E+90,8", &f, &why), LineParse::kBad);
  // ... and an id field
  EXPECT_EQ(parseCsvLine("1.0,0,5.90E+90,00000000001c4800,8", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCsvLine("5.90E+90x,0,180,00000000001c4800,8", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCsvLine("", &f, &why), LineParse::kBad);
  EXPECT_EQ(why, "empty line");
  EXPECT_EQ(parseCsvLine("1.0,0,180,00000000001c4800", &f, &why), LineParse::kBad);      // 4 columns
  EXPECT_EQ(parseCsvLine("1.0,0,180,00000000001c4800,8,9", &f, &why), LineParse::kBad);  // 6 columns
  EXPECT_NE(why.find("column"), std::string::npos);
  EXPECT_EQ(parseCsvLine("1.0,0,180,00000000001c4800,8,9,1,2,3,4,5,6,7,8,9,0,1,2,3,4,5,6,7,8,9,0,1,2,3,4,5,6,7",
                         &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCsvLine("1.0,0,-180,00,1", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCsvLine("1.0,0,180,zz,1", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCsvLine("nan,0,180,00,1", &f, &why), LineParse::kBad);
  EXPECT_EQ(parseCsvLine("1.0,300,180,00,1", &f, &why), LineParse::kBad);  // bus > 255
  EXPECT_EQ(parseCsvLine("1.0,0,180,00,99", &f, &why), LineParse::kBad);   // length > 64
}

TEST(CsvLine, HeaderSetsColumnOrderAndHexIds) {
  CsvColumns cols;
  Frame f;
  std::string why;
  ASSERT_EQ(parseCsvLine("Bus,MessageID,Message,MessageLength,Time,DateTime", &f, &why, &cols), LineParse::kSkip);
  EXPECT_EQ(cols.time, 4);
  EXPECT_EQ(cols.count, 6);
  ASSERT_EQ(parseCsvLine("1,0x180,0x074000fce0f9c100,8,12.5,2020-10-14T18:00:00", &f, &why, &cols), LineParse::kFrame);
  EXPECT_EQ(f.id, 0x180u);
  EXPECT_EQ(f.bus, 1);
  EXPECT_DOUBLE_EQ(f.stamp_s, 12.5);
  EXPECT_EQ(parseCsvLine("1,0x180,0x074000fce0f9c100,8,12.5", &f, &why, &cols), LineParse::kBad);  // 5 of 6
  EXPECT_EQ(parseCsvLine("Time,Bus,Message,MessageLength", &f, &why, &cols), LineParse::kBad);  // no MessageID
}

TEST(LogFrameSource, CountsBadLinesAndKeepsReading) {
  std::istringstream in(
      "Time,Bus,MessageID,Message,MessageLength\n"
      "1.00,0,180,00000000001c4800,8\n"
      "\n"
      "1.01,0,180,5.90E+90,8\n"
      "1.02,0,180,000000001c4800,8\n"
      "1.03,0,180\n"
      "1.04,1,384,074000fce0f9c100,8\n");
  LogFrameSource src(in, LogFormat::kCsv, "test");
  Frame f;
  ASSERT_EQ(src.read(&f, 0), ReadStatus::kFrame);
  EXPECT_DOUBLE_EQ(f.stamp_s, 1.00);
  ASSERT_EQ(src.read(&f, 0), ReadStatus::kFrame);
  EXPECT_DOUBLE_EQ(f.stamp_s, 1.04);
  EXPECT_EQ(src.read(&f, 0), ReadStatus::kEnd);
  EXPECT_EQ(src.counters().lines, 7u);
  EXPECT_EQ(src.counters().frames, 2u);
  EXPECT_EQ(src.counters().skipped, 1u);
  EXPECT_EQ(src.counters().bad_lines, 4u);
  EXPECT_EQ(src.counters().first_bad_line, 3u);
  EXPECT_EQ(src.counters().first_bad_reason, "empty line");
}

TEST(LogFrameSource, MissingFileThrows) {
  EXPECT_THROW(LogFrameSource("/nonexistent/drive.candump", LogFormat::kCandump), std::runtime_error);
}

TEST(LogFrameSource, BundledSampleReadsCleanly) {
  // data/sample_drive.candump and .csv (make_sample_drive.py) hold the same frames.
  LogFrameSource a("data/sample_drive.candump", LogFormat::kCandump);
  LogFrameSource b("data/sample_drive.csv", LogFormat::kCsv);
  Frame fa, fb;
  uint64_t n = 0;
  while (a.read(&fa, 0) == ReadStatus::kFrame) {
    ASSERT_EQ(b.read(&fb, 0), ReadStatus::kFrame);
    ASSERT_EQ(fa.id, fb.id);
    ASSERT_EQ(fa.bus, fb.bus);
    ASSERT_EQ(fa.dlc, fb.dlc);
    ASSERT_NEAR(fa.stamp_s, fb.stamp_s, 1e-6);
    ASSERT_EQ(fa.data, fb.data);
    ++n;
  }
  EXPECT_EQ(b.read(&fb, 0), ReadStatus::kEnd);
  EXPECT_GT(n, 10000u);
  EXPECT_EQ(a.counters().bad_lines, 0u);
  EXPECT_EQ(b.counters().bad_lines, 0u);
}

TEST(QueueFrameSource, FifoTimeoutCloseAndDrop) {
  QueueFrameSource q(2);
  Frame f;
  EXPECT_EQ(q.read(&f, 0.01), ReadStatus::kTimeout);
  for (uint32_t id = 1; id <= 3; ++id) {
    Frame in;
    in.id = id;
    q.push(in);
  }
  EXPECT_EQ(q.dropped(), 1u);  // the oldest (id 1) went
  ASSERT_EQ(q.read(&f, 0), ReadStatus::kFrame);
  EXPECT_EQ(f.id, 2u);
  q.close();
  ASSERT_EQ(q.read(&f, 0), ReadStatus::kFrame);
  EXPECT_EQ(f.id, 3u);
  EXPECT_EQ(q.read(&f, 0), ReadStatus::kEnd);
}

TEST(ReplayPacer, RealTimeFasterAndAsFastAsPossible) {
  ReplayPacer real(1.0);
  EXPECT_DOUBLE_EQ(real.delayFor(100.0, 5.0), 0.0);   // anchors
  EXPECT_NEAR(real.delayFor(100.5, 5.1), 0.4, 1e-12);  // due at wall 5.5
  ReplayPacer fast(10.0);
  fast.delayFor(100.0, 0.0);
  EXPECT_NEAR(fast.delayFor(101.0, 0.0), 0.1, 1e-12);
  ReplayPacer afap(0.0);
  afap.delayFor(100.0, 0.0);
  EXPECT_DOUBLE_EQ(afap.delayFor(200.0, 0.0), 0.0);
  // a stamp going backwards re-anchors instead of waiting or bursting
  EXPECT_DOUBLE_EQ(real.delayFor(50.0, 6.0), 0.0);
  EXPECT_NEAR(real.delayFor(51.0, 6.0), 1.0, 1e-12);
  // far behind (a stalled consumer): re-anchor, no burst of zero delays for the backlog
  EXPECT_DOUBLE_EQ(real.delayFor(52.0, 20.0), 0.0);
  EXPECT_NEAR(real.delayFor(52.5, 20.0), 0.5, 1e-12);
}
