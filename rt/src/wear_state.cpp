#include "ringguard/rt/wear_state.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "ringguard/models/artefact_checksum.hpp"

namespace ringguard::rt {

namespace {

constexpr char kMagic[8] = {'R', 'G', 'W', 'E', 'A', 'R', '\0', '\1'};
constexpr std::size_t kFixedHeader = 8 + 4 + 4 + 8 + 8 + 8 + 4;
constexpr std::uint32_t kMaxCells = 361U * 100000U;  // far beyond any grid: a size sanity bound
constexpr std::uint32_t kMaxHash = 256;

template <class T>
void put(std::string& b, T v) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  b.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

template <class T>
T get(const std::string& b, std::size_t& at) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, b.data() + at, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  at += sizeof(T);
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

std::string errno_text(int e) { return std::strerror(e); }

bool fsync_dir(const std::filesystem::path& dir, std::string& error) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot open folder " + dir.string() + " to sync it: " + errno_text(errno);
    return false;
  }
  const bool ok = ::fsync(fd) == 0;
  if (!ok) error = "fsync of folder " + dir.string() + " failed: " + errno_text(errno);
  ::close(fd);
  return ok;
}

}  // namespace

const char* wear_state_status_name(WearStateStatus s) noexcept {
  switch (s) {
    case WearStateStatus::kOk:
      return "ok";
    case WearStateStatus::kMissing:
      return "missing";
    case WearStateStatus::kUnreadable:
      return "unreadable";
    case WearStateStatus::kCorrupt:
      return "corrupt";
  }
  return "unknown";
}

WearStateResult load_wear_state(const std::string& path, WearState& out) {
  out = WearState{};
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return {WearStateStatus::kMissing, path + ": no wear state (first start)"};
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) return {WearStateStatus::kUnreadable, path + ": cannot open: " + errno_text(errno)};
  std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return {WearStateStatus::kUnreadable, path + ": read error"};
  const auto corrupt = [&](const std::string& why) {
    return WearStateResult{WearStateStatus::kCorrupt, path + ": corrupt wear state: " + why};
  };
  if (b.size() < kFixedHeader + 8) {
    return corrupt(std::to_string(b.size()) + " bytes, shorter than any state file");
  }
  if (std::memcmp(b.data(), kMagic, sizeof kMagic) != 0) {
    return corrupt("not a ringguard wear state (magic)");
  }
  std::size_t at = sizeof kMagic;
  WearState s;
  s.nodes = get<std::uint32_t>(b, at);
  s.bore_cells = get<std::uint32_t>(b, at);
  s.running_s = get<double>(b, at);
  s.steps = get<std::uint64_t>(b, at);
  s.saved_unix_s = get<std::int64_t>(b, at);
  const auto hash_len = get<std::uint32_t>(b, at);
  if (s.nodes == 0 || s.bore_cells == 0 || s.nodes > 361 ||
      static_cast<std::uint64_t>(s.nodes) * s.bore_cells > kMaxCells || hash_len > kMaxHash) {
    return corrupt("implausible header (nodes " + std::to_string(s.nodes) + ", cells " +
                   std::to_string(s.bore_cells) + ", hash length " + std::to_string(hash_len) +
                   ")");
  }
  const std::size_t values = static_cast<std::size_t>(s.nodes) * s.bore_cells + s.nodes;
  const std::size_t expect = kFixedHeader + hash_len + values * 8 + 8;
  if (b.size() != expect) {
    return corrupt(std::to_string(b.size()) + " bytes, the header needs " + std::to_string(expect) +
                   " (truncated or appended to)");
  }
  std::size_t crc_at = expect - 8;
  const std::uint64_t stored = get<std::uint64_t>(b, crc_at);
  const std::uint64_t crc = models::crc64(std::string_view(b.data(), expect - 8));
  if (crc != stored) {
    return corrupt("checksum " + models::checksum_hex(crc) + " differs from the stored " +
                   models::checksum_hex(stored));
  }
  s.config_hash = b.substr(at, hash_len);
  at += hash_len;
  s.bore_wear_m.resize(static_cast<std::size_t>(s.nodes) * s.bore_cells);
  s.ring_wear_m.resize(s.nodes);
  for (double& v : s.bore_wear_m) v = get<double>(b, at);
  for (double& v : s.ring_wear_m) v = get<double>(b, at);
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0.0; };
  if (!std::isfinite(s.running_s) || s.running_s < 0.0) return corrupt("running time not ≥ 0");
  for (const double v : s.bore_wear_m) {
    if (bad(v)) return corrupt("a bore wear value is negative or not finite");
  }
  for (const double v : s.ring_wear_m) {
    if (bad(v)) return corrupt("a ring wear value is negative or not finite");
  }
  out = std::move(s);
  return {WearStateStatus::kOk, path + ": wear state of " + std::to_string(out.nodes) + " × " +
                                    std::to_string(out.bore_cells) + " cells, " +
                                    std::to_string(out.running_s / 3600.0) + " running hours"};
}

std::string wear_state_mismatch(const WearState& s, const std::string& config_hash,
                                std::uint32_t nodes, std::uint32_t bore_cells) {
  if (s.nodes != nodes || s.bore_cells != bore_cells) {
    return "made for a " + std::to_string(s.nodes) + " × " + std::to_string(s.bore_cells) +
           " wear grid, this configuration has " + std::to_string(nodes) + " × " +
           std::to_string(bore_cells);
  }
  if (s.config_hash != config_hash) {
    return "made under configuration " + s.config_hash + ", this one is " + config_hash;
  }
  return {};
}

bool save_wear_state(const std::string& path, const WearState& s, std::string& error) {
  const std::size_t cells = static_cast<std::size_t>(s.nodes) * s.bore_cells;
  if (s.nodes == 0 || s.bore_wear_m.size() != cells || s.ring_wear_m.size() != s.nodes ||
      s.config_hash.size() > kMaxHash) {
    error = "wear state to save has inconsistent sizes";
    return false;
  }
  std::string b;
  b.reserve(kFixedHeader + s.config_hash.size() + (cells + s.nodes) * 8 + 8);
  b.append(kMagic, sizeof kMagic);
  put<std::uint32_t>(b, s.nodes);
  put<std::uint32_t>(b, s.bore_cells);
  put<double>(b, s.running_s);
  put<std::uint64_t>(b, s.steps);
  put<std::int64_t>(b, s.saved_unix_s);
  put<std::uint32_t>(b, static_cast<std::uint32_t>(s.config_hash.size()));
  b += s.config_hash;
  for (const double v : s.bore_wear_m) put<double>(b, v);
  for (const double v : s.ring_wear_m) put<double>(b, v);
  put<std::uint64_t>(b, models::crc64(b));

  const std::filesystem::path target(path);
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "cannot create " + tmp + ": " + errno_text(errno);
    return false;
  }
  std::size_t done = 0;
  while (done < b.size()) {
    const ssize_t w = ::write(fd, b.data() + done, b.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      error = "writing " + tmp + " failed: " + errno_text(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) {
    error = "fsync of " + tmp + " failed: " + errno_text(errno);
    ::close(fd);
    ::unlink(tmp.c_str());
    return false;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    error = "renaming " + tmp + " to " + path + " failed: " + errno_text(errno);
    ::unlink(tmp.c_str());
    return false;
  }
  return fsync_dir(target.parent_path(), error);
}

std::string set_aside_wear_state(const std::string& path, std::string& error) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
  std::string to = path + ".corrupt-" + stamp;
  std::error_code ec;
  for (int k = 1; std::filesystem::exists(to, ec) && k < 1000; ++k) {
    to = path + ".corrupt-" + stamp + "-" + std::to_string(k);
  }
  std::filesystem::rename(path, to, ec);
  if (ec) {
    error = "cannot set " + path + " aside: " + ec.message();
    return {};
  }
  return to;
}

void WearSnapshots::resize(std::size_t nodes, std::size_t bore_cells) {
  for (WearSnapshot& s : buffers_) {
    s = WearSnapshot{};
    s.bore_wear_m.assign(nodes * bore_cells, 0.0);
    s.ring_wear_m.assign(nodes, 0.0);
  }
  back_ = 0;
  front_ = 1;
  middle_.store(2, std::memory_order_relaxed);
  have_front_ = false;
  published_.store(0, std::memory_order_relaxed);
}

void WearSnapshots::publish() noexcept {
  // Release: the back buffer's contents are visible to the reader that acquires it.
  const std::uint8_t old =
      middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
  back_ = static_cast<std::uint8_t>(old & 0x3);
  published_.fetch_add(1, std::memory_order_relaxed);
}

const WearSnapshot* WearSnapshots::latest() noexcept {
  if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = static_cast<std::uint8_t>(old & 0x3);
    have_front_ = true;
  }
  return have_front_ ? &buffers_[front_] : nullptr;
}

}  // namespace ringguard::rt
