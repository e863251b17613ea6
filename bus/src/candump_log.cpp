#include "ringguard/bus/candump_log.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace ringguard::bus {

namespace {

constexpr char kHexUpper[] = "0123456789ABCDEF";

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

LogParseResult fail(LogError e, std::size_t index) noexcept { return {e, index + 1}; }

// Parses the frame token `t` (which starts at column offset `base` of the line).
LogParseResult parse_frame(std::string_view t, std::size_t base, CanFrame& f) noexcept {
  const std::size_t hash = t.find('#');
  if (hash != 3 && hash != 8) return fail(LogError::kIdentifier, base);
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hex_value(t[i]);
    if (v < 0) return fail(LogError::kIdentifier, base + i);
    value = (value << 4) | static_cast<std::uint32_t>(v);
  }
  f = CanFrame{};
  if (hash == 3) {
    if (value > kCanSffMask) return fail(LogError::kIdentifierRange, base);
    f.can_id = value;
  } else if ((value & kCanErrFlag) != 0) {
    if ((value & (kCanEffFlag | kCanRtrFlag)) != 0) {
      return fail(LogError::kIdentifierRange, base);
    }
    f.can_id = value;
  } else {
    if (value > kCanEffMask) return fail(LogError::kIdentifierRange, base);
    f.can_id = value | kCanEffFlag;
  }
  std::size_t i = hash + 1;
  if (i < t.size() && (t[i] == 'R' || t[i] == 'r')) {
    if (f.error()) return fail(LogError::kRemote, base + i);
    f.can_id |= kCanRtrFlag;
    ++i;
    if (i < t.size()) {
      if (!is_digit(t[i]) || t[i] > '8') return fail(LogError::kRemote, base + i);
      f.len = static_cast<std::uint8_t>(t[i] - '0');
      ++i;
    }
    if (i != t.size()) return fail(LogError::kRemote, base + i);
    return {};
  }
  std::size_t max_len = kCanMaxLen;
  if (i < t.size() && t[i] == '#') {
    ++i;
    const int flags = i < t.size() ? hex_value(t[i]) : -1;
    if (flags < 0) return fail(LogError::kFdFlags, base + i);
    f.fd = true;
    f.fd_flags = static_cast<std::uint8_t>(flags);
    max_len = kCanFdMaxLen;
    ++i;
  }
  const std::size_t data_start = i;
  std::size_t n = 0;
  while (i < t.size()) {
    const int hi = hex_value(t[i]);
    if (hi < 0) return fail(LogError::kData, base + i);
    if (i + 1 >= t.size()) return fail(LogError::kData, base + i + 1);
    const int lo = hex_value(t[i + 1]);
    if (lo < 0) return fail(LogError::kData, base + i + 1);
    if (n >= max_len) return fail(LogError::kDataLength, base + i);
    f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  f.len = static_cast<std::uint8_t>(n);
  if (f.fd && !valid_fd_len(f.len)) return fail(LogError::kDataLength, base + data_start);
  return {};
}

char* put_hex(char* p, std::uint32_t v, int digits) noexcept {
  for (int d = digits - 1; d >= 0; --d) *p++ = kHexUpper[(v >> (4 * d)) & 0xFU];
  return p;
}

char* put_decimal(char* p, std::uint64_t v, int min_digits) noexcept {
  char tmp[24];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n < min_digits) tmp[n++] = '0';
  while (n > 0) *p++ = tmp[--n];
  return p;
}

const char* error_explanation(LogError e) noexcept {
  switch (e) {
    case LogError::kOk:
      return "no error";
    case LogError::kBlank:
      return "blank line";
    case LogError::kTimestamp:
      return "bad timestamp: expected '(seconds.fraction)' such as '(1700000000.123456)' at "
             "the start of the line, followed by one space";
    case LogError::kInterface:
      return "bad interface name: expected 1 to 15 characters after the timestamp";
    case LogError::kFrameMissing:
      return "no frame: expected '<id>#<data>' after the interface name";
    case LogError::kIdentifier:
      return "bad identifier: expected 3 hex digits (standard) or 8 (extended / error frame) "
             "followed by '#'";
    case LogError::kIdentifierRange:
      return "identifier out of range: a 3-digit id is at most 7FF, an 8-digit one at most "
             "1FFFFFFF or an error frame 2xxxxxxx";
    case LogError::kData:
      return "bad data: expected pairs of hex digits after '#'";
    case LogError::kDataLength:
      return "bad data length: at most 8 bytes (CAN FD: 0-8, 12, 16, 20, 24, 32, 48 or 64)";
    case LogError::kRemote:
      return "bad remote frame: expected 'R' optionally followed by one length digit 0-8";
    case LogError::kFdFlags:
      return "bad CAN FD flags: expected one hex digit after '##'";
    case LogError::kTrailing:
      return "unexpected text after the frame (only ' R' or ' T' may follow)";
  }
  return "unknown error";
}

}  // namespace

std::string_view LogRecord::interface_name() const noexcept {
  return std::string_view(interface.data(), ::strnlen(interface.data(), interface.size()));
}

bool LogRecord::set_interface(std::string_view name) noexcept {
  if (name.empty() || name.size() > kMaxInterfaceName) return false;
  for (const char c : name) {
    if (c == ' ' || c == '\t' || c == '\0' || c == '\n' || c == '\r') return false;
  }
  interface.fill('\0');
  std::memcpy(interface.data(), name.data(), name.size());
  return true;
}

const char* log_error_name(LogError e) noexcept {
  switch (e) {
    case LogError::kOk:
      return "ok";
    case LogError::kBlank:
      return "blank";
    case LogError::kTimestamp:
      return "timestamp";
    case LogError::kInterface:
      return "interface";
    case LogError::kFrameMissing:
      return "frame_missing";
    case LogError::kIdentifier:
      return "identifier";
    case LogError::kIdentifierRange:
      return "identifier_range";
    case LogError::kData:
      return "data";
    case LogError::kDataLength:
      return "data_length";
    case LogError::kRemote:
      return "remote";
    case LogError::kFdFlags:
      return "fd_flags";
    case LogError::kTrailing:
      return "trailing";
  }
  return "unknown";
}

LogParseResult parse_candump_line(std::string_view line, LogRecord& out) noexcept {
  if (line.find_first_not_of(' ') == std::string_view::npos) return {LogError::kBlank, 1};
  if (line.back() == '\r') return fail(LogError::kTrailing, line.size() - 1);
  std::size_t i = 0;
  if (line[i] != '(') return fail(LogError::kTimestamp, i);
  ++i;
  // Seconds: at most 10 digits and below 9e9 so that the nanoseconds fit an int64.
  std::int64_t sec = 0;
  const std::size_t sec_start = i;
  while (i < line.size() && is_digit(line[i])) {
    if (i - sec_start >= 10) return fail(LogError::kTimestamp, i);
    sec = sec * 10 + (line[i] - '0');
    ++i;
  }
  if (i == sec_start || sec >= 9'000'000'000LL) return fail(LogError::kTimestamp, i);
  if (i >= line.size() || line[i] != '.') return fail(LogError::kTimestamp, i);
  ++i;
  std::int64_t frac = 0;
  const std::size_t frac_start = i;
  while (i < line.size() && is_digit(line[i])) {
    if (i - frac_start >= 9) return fail(LogError::kTimestamp, i);
    frac = frac * 10 + (line[i] - '0');
    ++i;
  }
  const std::size_t frac_digits = i - frac_start;
  if (frac_digits == 0) return fail(LogError::kTimestamp, i);
  for (std::size_t d = frac_digits; d < 9; ++d) frac *= 10;
  if (i >= line.size() || line[i] != ')') return fail(LogError::kTimestamp, i);
  ++i;
  if (i >= line.size() || line[i] != ' ') return fail(LogError::kTimestamp, i);
  while (i < line.size() && line[i] == ' ') ++i;  // candump pads names to the longest one

  const std::size_t if_start = i;
  while (i < line.size() && line[i] != ' ') ++i;
  if (i == if_start || i - if_start > kMaxInterfaceName) {
    return fail(LogError::kInterface, if_start);
  }
  const std::string_view iface = line.substr(if_start, i - if_start);
  if (i >= line.size()) return fail(LogError::kFrameMissing, i);
  while (i < line.size() && line[i] == ' ') ++i;
  if (i >= line.size()) return fail(LogError::kFrameMissing, i);

  const std::size_t frame_start = i;
  while (i < line.size() && line[i] != ' ') ++i;
  CanFrame frame;
  if (const LogParseResult r =
          parse_frame(line.substr(frame_start, i - frame_start), frame_start, frame);
      r.error != LogError::kOk) {
    return r;
  }
  char direction = '\0';
  if (i < line.size()) {
    // Only " R" / " T" (candump -x) may follow.
    if (line.size() - i == 2 && (line[i + 1] == 'R' || line[i + 1] == 'T')) {
      direction = line[i + 1];
    } else {
      return fail(LogError::kTrailing, i);
    }
  }
  out.time_ns = sec * 1'000'000'000LL + frac;
  out.interface.fill('\0');
  std::memcpy(out.interface.data(), iface.data(), iface.size());
  out.frame = frame;
  out.direction = direction;
  return {};
}

std::size_t format_candump_line(const LogRecord& r, std::span<char> out) noexcept {
  const CanFrame& f = r.frame;
  const std::string_view iface = r.interface_name();
  const std::size_t max_data = f.fd ? kCanFdMaxLen : kCanMaxLen;
  if (iface.empty() || r.time_ns < 0 || f.len > max_data) return 0;
  // "(" 10 digits "." 6 digits ") " name " " id(≤ 8) "#" ["#F"] data [" R"]: ≤ 177 < kMaxLogLine.
  const std::size_t need = 20 + iface.size() + 1 + 8 + 1 + 2 + 2 * std::size_t{f.len} + 2;
  if (out.size() < need) return 0;
  char* p = out.data();
  const auto sec = static_cast<std::uint64_t>(r.time_ns / 1'000'000'000LL);
  const auto usec = static_cast<std::uint64_t>((r.time_ns % 1'000'000'000LL) / 1000);
  *p++ = '(';
  p = put_decimal(p, sec, 10);
  *p++ = '.';
  p = put_decimal(p, usec, 6);
  *p++ = ')';
  *p++ = ' ';
  std::memcpy(p, iface.data(), iface.size());
  p += iface.size();
  *p++ = ' ';
  if (f.error()) {
    p = put_hex(p, f.can_id & (kCanErrMask | kCanErrFlag), 8);
  } else if (f.extended()) {
    p = put_hex(p, f.can_id & kCanEffMask, 8);
  } else {
    p = put_hex(p, f.can_id & kCanSffMask, 3);
  }
  *p++ = '#';
  if (!f.fd && f.remote()) {
    *p++ = 'R';
    if (f.len > 0 && f.len <= kCanMaxLen) *p++ = static_cast<char>('0' + f.len);
  } else {
    if (f.fd) {
      *p++ = '#';
      *p++ = kHexUpper[f.fd_flags & 0xFU];
    }
    for (std::size_t k = 0; k < f.len; ++k) {
      *p++ = kHexUpper[f.data[k] >> 4];
      *p++ = kHexUpper[f.data[k] & 0xFU];
    }
  }
  if (r.direction == 'R' || r.direction == 'T') {
    *p++ = ' ';
    *p++ = r.direction;
  }
  return static_cast<std::size_t>(p - out.data());
}

bool parse_candump_text(std::string_view text, std::string_view name, std::vector<LogRecord>& out,
                        LogFileError& err) {
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    ++line_no;
    pos = end + 1;
    LogRecord rec;
    const LogParseResult r = parse_candump_line(line, rec);
    if (r.error == LogError::kBlank) continue;
    if (r.error != LogError::kOk) {
      err.line = line_no;
      err.column = r.column;
      err.error = r.error;
      std::ostringstream msg;
      msg << name << ':' << line_no << ':' << r.column << ": " << error_explanation(r.error);
      if (r.column >= 1 && r.column <= line.size()) {
        const char c = line[r.column - 1];
        msg << " (found ";
        if (c == '\r') {
          msg << "a carriage return: CRLF line ends are not candump's";
        } else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) {
          msg << "byte 0x" << kHexUpper[static_cast<unsigned char>(c) >> 4]
              << kHexUpper[static_cast<unsigned char>(c) & 0xFU];
        } else {
          msg << '\'' << c << '\'';
        }
        msg << ')';
      } else {
        msg << " (found the end of the line)";
      }
      msg << " in line '" << line.substr(0, 120) << (line.size() > 120 ? "...'" : "'");
      err.message = msg.str();
      return false;
    }
    out.push_back(rec);
  }
  return true;
}

bool read_candump_file(const std::string& path, std::vector<LogRecord>& out, LogFileError& err) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    err = LogFileError{};
    err.message = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    err = LogFileError{};
    err.message = path + ": read error";
    return false;
  }
  return parse_candump_text(ss.str(), path, out, err);
}

bool write_candump_file(const std::string& path, std::span<const LogRecord> records,
                        std::string& err) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  if (!o) {
    err = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  std::array<char, kMaxLogLine> buf{};
  std::size_t index = 0;
  for (const LogRecord& r : records) {
    const std::size_t n = format_candump_line(r, buf);
    if (n == 0) {
      err = path + ": record " + std::to_string(index) +
            " cannot be written (empty interface name, negative time or length beyond 8 / 64)";
      return false;
    }
    o.write(buf.data(), static_cast<std::streamsize>(n));
    o.put('\n');
    ++index;
  }
  o.flush();
  if (!o) {
    err = path + ": write error";
    return false;
  }
  return true;
}

}  // namespace ringguard::bus
