// candump -L reader / writer (bus/candump_log.hpp) against lines written by hand from the
// can-utils format (lib.c sprint_canframe, candump.c "(%010lu.%06lu) %s %s"), a fixture
// file in that format, byte-exact write → read → write, and malformed lines (error kind,
// line, column, never a crash).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "no_alloc.hpp"
#include "ringguard/bus/candump_log.hpp"
#include "rng.hpp"

namespace {

using namespace ringguard::bus;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string format(const LogRecord& r) {
  std::array<char, kMaxLogLine> buf{};
  const std::size_t n = format_candump_line(r, buf);
  return std::string(buf.data(), n);
}

LogRecord record(std::int64_t t_ns, const char* iface, const CanFrame& f) {
  LogRecord r;
  r.time_ns = t_ns;
  EXPECT_TRUE(r.set_interface(iface));
  r.frame = f;
  return r;
}

CanFrame frame(std::uint32_t can_id, std::vector<std::uint8_t> data, bool fd = false,
               std::uint8_t flags = 0) {
  CanFrame f;
  f.can_id = can_id;
  f.fd = fd;
  f.fd_flags = flags;
  f.len = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  return f;
}

TEST(Candump, FormatsEveryFrameKindAsCanUtilsDoes) {
  const std::int64_t t = 1'700'000'000'123'456'000LL;
  EXPECT_EQ(format(record(t, "vcan0", frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}))),
            "(1700000000.123456) vcan0 123#DEADBEEF");
  EXPECT_EQ(format(record(t, "vcan0", frame(0x00A, {}))), "(1700000000.123456) vcan0 00A#");
  EXPECT_EQ(format(record(t, "can1", frame(kCanEffFlag | 0x12345, {0x11, 0x22}))),
            "(1700000000.123456) can1 00012345#1122");
  EXPECT_EQ(format(record(t, "vcan0", frame(kCanErrFlag | 0x80, {0, 0, 0, 0, 0, 0, 0, 0}))),
            "(1700000000.123456) vcan0 20000080#0000000000000000");
  CanFrame rtr = frame(kCanRtrFlag | 0x123, {});
  EXPECT_EQ(format(record(t, "vcan0", rtr)), "(1700000000.123456) vcan0 123#R");
  rtr.len = 4;
  EXPECT_EQ(format(record(t, "vcan0", rtr)), "(1700000000.123456) vcan0 123#R4");
  EXPECT_EQ(format(record(t, "vcan0", frame(0x123, {0xDE, 0xAD}, true, kCanFdBrs))),
            "(1700000000.123456) vcan0 123##1DEAD");
  // Seconds are zero-padded to 10 digits, microseconds to 6; nanoseconds are truncated.
  EXPECT_EQ(format(record(12'000'001'999LL, "vcan0", frame(0x1, {0x01}))),
            "(0000000012.000001) vcan0 001#01");
  LogRecord dir = record(t, "vcan0", frame(0x7FF, {0xFF}));
  dir.direction = 'T';
  EXPECT_EQ(format(dir), "(1700000000.123456) vcan0 7FF#FF T");
}

TEST(Candump, ParsesTheFixtureFile) {
  std::vector<LogRecord> recs;
  LogFileError err;
  const std::string path = std::string(RINGGUARD_SOURCE_DIR) + "/tests/data/can/sample.log";
  ASSERT_TRUE(read_candump_file(path, recs, err)) << err.message;
  ASSERT_EQ(recs.size(), 12U);
  EXPECT_EQ(recs[0].time_ns, 1'700'000'000'000'000'000LL);
  EXPECT_EQ(recs[0].interface_name(), "vcan0");
  EXPECT_EQ(recs[0].frame, frame(0x0A0, {0xAA, 0x06, 0x00, 0x00, 0x00, 0xC0, 0x42, 0x95}));
  EXPECT_EQ(recs[1].time_ns, 1'700'000'000'000'100'000LL);
  EXPECT_EQ(recs[2].frame, frame(0x7FF, {}));
  EXPECT_EQ(recs[3].frame,
            frame(kCanEffFlag | 0x12345678, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}));
  EXPECT_TRUE(recs[4].frame.remote());
  EXPECT_EQ(recs[4].frame.len, 0);
  EXPECT_EQ(recs[5].frame.len, 4);
  EXPECT_TRUE(recs[6].frame.error());
  EXPECT_EQ(recs[6].frame.id(), 0x80U);
  EXPECT_FALSE(recs[6].frame.extended());
  EXPECT_EQ(recs[7].frame.id(), 0x04U);
  EXPECT_EQ(recs[7].frame.data[1], 0x20);
  EXPECT_EQ(recs[8].interface_name(), "can1");
  EXPECT_EQ(recs[8].frame, frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}, true, kCanFdBrs));
  EXPECT_EQ(recs[9].frame.len, 12);
  EXPECT_TRUE(recs[9].frame.extended() && recs[9].frame.fd);
  EXPECT_EQ(recs[9].frame.fd_flags, kCanFdBrs | kCanFdEsi);
  EXPECT_EQ(recs[10].direction, 'R');
  EXPECT_EQ(recs[11].direction, 'T');
}

TEST(Candump, FixtureWriteReadWriteIsByteExact) {
  const std::string src = std::string(RINGGUARD_SOURCE_DIR) + "/tests/data/can/sample.log";
  const std::string out1 = std::string(RINGGUARD_BINARY_DIR) + "/test_can_candump_1.log";
  const std::string out2 = std::string(RINGGUARD_BINARY_DIR) + "/test_can_candump_2.log";
  std::vector<LogRecord> a, b;
  LogFileError err;
  std::string werr;
  ASSERT_TRUE(read_candump_file(src, a, err)) << err.message;
  ASSERT_TRUE(write_candump_file(out1, a, werr)) << werr;
  EXPECT_EQ(read_file(out1), read_file(src));  // the fixture is in candump's own format
  ASSERT_TRUE(read_candump_file(out1, b, err)) << err.message;
  ASSERT_TRUE(write_candump_file(out2, b, werr)) << werr;
  EXPECT_EQ(read_file(out2), read_file(out1));
  std::remove(out1.c_str());
  std::remove(out2.c_str());
}

TEST(Candump, RandomRecordsWriteReadWriteIsByteExact) {
  auto rng = ringguard::test::test_rng();
  std::vector<LogRecord> recs;
  const std::uint8_t fd_lens[] = {0, 1, 5, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int i = 0; i < 500; ++i) {
    LogRecord r;
    r.time_ns = static_cast<std::int64_t>(rng() % 9'000'000'000ULL) * 1'000'000'000LL +
                static_cast<std::int64_t>(rng() % 1'000'000) * 1000;
    r.set_interface(i % 3 == 0 ? "vcan0" : i % 3 == 1 ? "can1" : "slcan_long_nm15");
    CanFrame& f = r.frame;
    switch (rng() % 5) {
      case 0:
        f.can_id = static_cast<std::uint32_t>(rng() % 0x800);
        break;
      case 1:
        f.can_id = kCanEffFlag | static_cast<std::uint32_t>(rng() % 0x20000000);
        break;
      case 2:
        f.can_id = kCanErrFlag | static_cast<std::uint32_t>(rng() % 0x400);
        break;
      case 3:
        f.can_id = kCanRtrFlag | static_cast<std::uint32_t>(rng() % 0x800);
        break;
      default:
        f.can_id = static_cast<std::uint32_t>(rng() % 0x800);
        f.fd = true;
        f.fd_flags = static_cast<std::uint8_t>(rng() % 4);
        break;
    }
    f.len = f.fd ? fd_lens[rng() % std::size(fd_lens)] : static_cast<std::uint8_t>(rng() % 9);
    if (f.error()) f.len = 8;
    for (std::size_t k = 0; k < f.len; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    if (rng() % 10 == 0) r.direction = rng() % 2 ? 'R' : 'T';
    recs.push_back(r);
  }
  const std::string out1 = std::string(RINGGUARD_BINARY_DIR) + "/test_can_candump_r1.log";
  const std::string out2 = std::string(RINGGUARD_BINARY_DIR) + "/test_can_candump_r2.log";
  std::string werr;
  ASSERT_TRUE(write_candump_file(out1, recs, werr)) << werr;
  std::vector<LogRecord> back;
  LogFileError err;
  ASSERT_TRUE(read_candump_file(out1, back, err)) << err.message;
  ASSERT_EQ(back.size(), recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) {
    ASSERT_EQ(back[i].time_ns, recs[i].time_ns) << i;
    ASSERT_EQ(back[i].interface_name(), recs[i].interface_name()) << i;
    // RTR frames carry no data bytes in the log: compare identifier and length only.
    if (recs[i].frame.remote()) {
      ASSERT_EQ(back[i].frame.can_id, recs[i].frame.can_id) << i;
      ASSERT_EQ(back[i].frame.len, recs[i].frame.len) << i;
    } else {
      ASSERT_EQ(back[i].frame, recs[i].frame) << i;
    }
    ASSERT_EQ(back[i].direction, recs[i].direction) << i;
  }
  ASSERT_TRUE(write_candump_file(out2, back, werr)) << werr;
  EXPECT_EQ(read_file(out2), read_file(out1));
  std::remove(out1.c_str());
  std::remove(out2.c_str());
}

struct BadLine {
  const char* line;
  LogError error;
  std::size_t column;  // 1-based, counted by hand; the frame starts at column 27
};

TEST(Candump, MalformedLinesGiveTheErrorAndColumn) {
  const std::vector<BadLine> cases{
      {"1700000000.000000) vcan0 123#00", LogError::kTimestamp, 1},
      {"(17000000000.000000) vcan0 123#00", LogError::kTimestamp, 12},  // 11th digit
      {"(1700000000.) vcan0 123#00", LogError::kTimestamp, 13},
      {"(1700000000.0000000000) vcan0 123#00", LogError::kTimestamp, 22},  // 10th fraction digit
      {"(1700000000.000000)vcan0 123#00", LogError::kTimestamp, 20},
      {"(9999999999.000000) vcan0 123#00", LogError::kTimestamp, 12},  // beyond int64 ns
      {"(1700000000.000000) vcan0", LogError::kFrameMissing, 26},
      {"(1700000000.000000) vcan0 ", LogError::kFrameMissing, 27},
      {"(1700000000.000000) averyveryverylongname 123#00", LogError::kInterface, 21},
      {"(1700000000.000000) vcan0 12#00", LogError::kIdentifier, 27},
      {"(1700000000.000000) vcan0 123", LogError::kIdentifier, 27},
      {"(1700000000.000000) vcan0 G23#00", LogError::kIdentifier, 27},
      {"(1700000000.000000) vcan0 800#00", LogError::kIdentifierRange, 27},
      {"(1700000000.000000) vcan0 A0000000#00", LogError::kIdentifierRange, 27},
      {"(1700000000.000000) vcan0 40000000#00", LogError::kIdentifierRange, 27},
      {"(1700000000.000000) vcan0 123#0", LogError::kData, 32},
      {"(1700000000.000000) vcan0 123#0G", LogError::kData, 32},
      {"(1700000000.000000) vcan0 123#00.11", LogError::kData, 33},
      {"(1700000000.000000) vcan0 123#001122334455667788", LogError::kDataLength, 47},
      {"(1700000000.000000) vcan0 123#R9", LogError::kRemote, 32},
      {"(1700000000.000000) vcan0 123#R44", LogError::kRemote, 33},
      {"(1700000000.000000) vcan0 20000080#R", LogError::kRemote, 36},
      {"(1700000000.000000) vcan0 123##", LogError::kFdFlags, 32},
      {"(1700000000.000000) vcan0 123##X00", LogError::kFdFlags, 32},
      {"(1700000000.000000) vcan0 123##0001122334455667788", LogError::kDataLength, 33},
      {"(1700000000.000000) vcan0 123#00 X", LogError::kTrailing, 33},
      {"(1700000000.000000) vcan0 123#00 R extra", LogError::kTrailing, 33},
      {"(1700000000.000000) vcan0 123#00\r", LogError::kTrailing, 33},
  };
  for (const BadLine& c : cases) {
    const std::string line = c.line;
    LogRecord r;
    r.time_ns = 42;
    const LogParseResult res = parse_candump_line(line, r);
    EXPECT_EQ(res.error, c.error) << "'" << line << "': got " << log_error_name(res.error);
    EXPECT_EQ(res.column, c.column) << "'" << line << "'";
    EXPECT_EQ(r.time_ns, 42) << "output must stay untouched";
  }
}

TEST(Candump, FileErrorNamesFileLineAndColumn) {
  const std::string text =
      "(1700000000.000000) vcan0 123#00\n"
      "\n"
      "(1700000000.000001) vcan0 123#0Z\n"
      "(1700000000.000002) vcan0 123#00\n";
  std::vector<LogRecord> recs;
  LogFileError err;
  EXPECT_FALSE(parse_candump_text(text, "capture.log", recs, err));
  EXPECT_EQ(err.line, 3U);
  EXPECT_EQ(err.column, 32U);
  EXPECT_EQ(err.error, LogError::kData);
  EXPECT_EQ(recs.size(), 1U);  // the records before the bad line
  EXPECT_NE(err.message.find("capture.log:3:32:"), std::string::npos) << err.message;
  EXPECT_NE(err.message.find("'Z'"), std::string::npos) << err.message;

  std::vector<LogRecord> none;
  EXPECT_FALSE(read_candump_file("/nonexistent/dir/x.log", none, err));
  EXPECT_NE(err.message.find("/nonexistent/dir/x.log"), std::string::npos);
}

TEST(Candump, GarbageNeverCrashesAndWhatParsesReformatsTheSame) {
  auto rng = ringguard::test::test_rng();
  const std::string seeds[] = {
      "(1700000000.000000) vcan0 0A0#AA06000000C04295",
      "(1700000000.001501) vcan0 123#R4",
      "(1700000000.002000) vcan0 20000080#0000000000000000",
      "(1700000000.003001) can1 00000123##300112233445566778899AABB",
      "(1700000000.004001) vcan0 0A1#0000 T",
  };
  const char alphabet[] = "0123456789ABCDEFabcdefRrTt#().: \t\r\xff\x01xyz";
  std::size_t parsed = 0;
  for (int n = 0; n < 20000; ++n) {
    std::string line = seeds[rng() % std::size(seeds)];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = line.empty() ? 0 : rng() % line.size();
      const char c = alphabet[rng() % (sizeof(alphabet) - 1)];
      switch (rng() % 3) {
        case 0:
          if (!line.empty()) line[pos] = c;
          break;
        case 1:
          line.insert(line.begin() + static_cast<std::ptrdiff_t>(pos), c);
          break;
        default:
          if (!line.empty()) line.erase(pos, 1 + rng() % 5);
          break;
      }
    }
    LogRecord r;
    const LogParseResult res = parse_candump_line(line, r);
    if (res.error == LogError::kOk) {
      ++parsed;
      const std::string again = format(r);
      ASSERT_FALSE(again.empty()) << line;
      LogRecord r2;
      ASSERT_EQ(parse_candump_line(again, r2).error, LogError::kOk) << again;
      ASSERT_EQ(format(r2), again);
    } else if (res.error != LogError::kBlank) {
      ASSERT_GE(res.column, 1U);
      ASSERT_LE(res.column, line.size() + 1) << line;
    }
  }
  EXPECT_GT(parsed, 100U);  // the mutations do leave some valid lines
}

TEST(Candump, LineParseAndFormatAllocateNothing) {
  const std::string line = "(1700000000.000100) vcan0 123#DEADBEEF";
  LogRecord r;
  std::array<char, kMaxLogLine> buf{};
  {
    ringguard::test::NoAllocationScope guard("candump line parse + format");
    for (int i = 0; i < 100; ++i) {
      (void)parse_candump_line(line, r);
      (void)format_candump_line(r, buf);
    }
  }
}

}  // namespace
