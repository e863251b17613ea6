// candump log files (`candump -L`, can-utils): one frame per line,
//
//   (1700000000.123456) vcan0 123#DEADBEEF
//
// exactly as can-utils lib.c sprint_canframe() and candump.c print them:
//   - timestamp `(%010lu.%06lu)`: seconds zero-padded to 10 digits, microseconds 6 digits
//     (CLOCK_REALTIME of the receive); one space; the interface name (≤ 15 characters); one
//     space; the frame.
//   - standard data frame `%03X#` + data bytes `%02X` each, upper-case hex, no separators:
//     `123#DEADBEEF`, `123#` for no data;
//   - extended data frame: 8 hex digits `%08X` of the 29-bit identifier: `12345678#11`;
//   - error frame: 8 hex digits of CAN_ERR_FLAG | class, then its 8 data bytes:
//     `20000080#0000000000000000` (a bus error);
//   - remote frame: `123#R`, or `123#R%d` with the requested length 1…8: `123#R4`;
//   - CAN FD frame: `##` and one hex digit of FD flags (BRS 1, ESI 2), then the data:
//     `123##1DEADBEEF` (FD even when 8 bytes or fewer).
//   Newer candump `-x` appends ` R` / ` T` (received / transmitted): read and written back.
// The reader accepts exactly this (also lower-case hex, fewer or more fraction digits up to 9,
// blank lines, which it skips); anything else is an error naming the line and column and what
// was expected — never a crash, never a partial record. write → read → write gives the same
// bytes for every file the writer produced (tests/unit/test_can_candump.cpp).
//
// parse_candump_line() and format_candump_line() are noexcept and allocate nothing; the
// file functions are for tools and tests (they allocate).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ringguard/bus/can_frame.hpp"

namespace ringguard::bus {

inline constexpr std::size_t kMaxInterfaceName = 15;  ///< IFNAMSIZ − 1

struct LogRecord {
  std::int64_t time_ns{0};  ///< CLOCK_REALTIME (ns); the log keeps microseconds
  std::array<char, kMaxInterfaceName + 1> interface {};  ///< NUL-terminated
  CanFrame frame;
  char direction{'\0'};  ///< 'R' / 'T' when the line carried candump -x's suffix, else '\0'

  [[nodiscard]] std::string_view interface_name() const noexcept;
  /// Sets the interface name; false (unchanged) when empty, too long or with spaces.
  bool set_interface(std::string_view name) noexcept;
};

enum class LogError : std::uint8_t {
  kOk = 0,
  kBlank,            ///< the line is empty (not an error for the file reader: skipped)
  kTimestamp,        ///< not `(seconds.fraction)`
  kInterface,        ///< interface name missing, longer than 15 characters
  kFrameMissing,     ///< no frame after the interface
  kIdentifier,       ///< not 3 (standard) or 8 (extended / error) hex digits before `#`
  kIdentifierRange,  ///< 3-digit id > 0x7FF, or 8-digit id with bits 30/31 set
  kData,             ///< an odd number of hex digits or a non-hex character in the data
  kDataLength,       ///< more than 8 data bytes (64 for FD), or an FD length CAN FD lacks
  kRemote,           ///< remote frame length not a single digit 0…8, or an RTR error frame
  kFdFlags,          ///< `##` not followed by one hex digit of flags
  kTrailing,         ///< unexpected text after the frame
};
[[nodiscard]] const char* log_error_name(LogError e) noexcept;

struct LogParseResult {
  LogError error{LogError::kOk};
  std::size_t column{0};  ///< 1-based column of the problem (0 when kOk)
};

/// Parses one line (without its newline; a trailing '\r' — a CRLF file — is kTrailing). On
/// any error `out` is untouched.
[[nodiscard]] LogParseResult parse_candump_line(std::string_view line, LogRecord& out) noexcept;

/// Writes the candump -L line of `r` (no newline) into `out`; returns its length, 0 when
/// `out` is too small (kMaxLogLine always suffices) or the record cannot be written (empty
/// interface, negative time, length beyond 8 / 64).
inline constexpr std::size_t kMaxLogLine = 200;
[[nodiscard]] std::size_t format_candump_line(const LogRecord& r, std::span<char> out) noexcept;

/// Why a file could not be read, with the place: "capture.log:12:9: bad data ...".
struct LogFileError {
  std::size_t line{0};    ///< 1-based; 0 for an I/O error
  std::size_t column{0};  ///< 1-based
  LogError error{LogError::kOk};
  std::string message;  ///< names the file, line, column, what was found and what is accepted
};

/// Reads every line of `text` (a whole log) into `out` (appended; on error the records of the
/// lines before the bad one are kept). `name` is used in messages.
bool parse_candump_text(std::string_view text, std::string_view name, std::vector<LogRecord>& out,
                        LogFileError& err);
/// Reads the file `path`. False with `err` on an I/O error or the first malformed line.
bool read_candump_file(const std::string& path, std::vector<LogRecord>& out, LogFileError& err);
/// Writes `records` (one line each, '\n' terminated). False with a message in `err`.
bool write_candump_file(const std::string& path, std::span<const LogRecord> records,
                        std::string& err);

}  // namespace ringguard::bus
