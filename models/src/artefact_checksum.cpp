// CRC-64/XZ and the artefact checksums: see artefact_checksum.hpp.
#include "ringguard/models/artefact_checksum.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <vector>

namespace ringguard::models {
namespace {

constexpr std::uint64_t kReflectedPoly = 0xC96C5795D7870F42ULL;

constexpr std::array<std::uint64_t, 256> make_table() {
  std::array<std::uint64_t, 256> t{};
  for (std::uint64_t i = 0; i < 256; ++i) {
    std::uint64_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? (c >> 1) ^ kReflectedPoly : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint64_t, 256> kTable = make_table();

}  // namespace

void Crc64::update(const std::uint8_t* data, std::size_t n) noexcept {
  std::uint64_t c = state_;
  for (std::size_t i = 0; i < n; ++i) c = kTable[(c ^ data[i]) & 0xFFU] ^ (c >> 8);
  state_ = c;
}

void Crc64::update(std::string_view bytes) noexcept {
  for (const char ch : bytes) update_byte(static_cast<std::uint8_t>(ch));
}

void Crc64::update_byte(std::uint8_t b) noexcept {
  state_ = kTable[(state_ ^ b) & 0xFFU] ^ (state_ >> 8);
}

void Crc64::update_u64_le(std::uint64_t v) noexcept {
  for (int k = 0; k < 8; ++k) update_byte(static_cast<std::uint8_t>(v >> (8 * k)));
}

std::uint64_t crc64(std::string_view bytes) noexcept {
  Crc64 c;
  c.update(bytes);
  return c.value();
}

std::uint64_t dataset_checksum(std::string_view path, const DatasetValues& v) noexcept {
  Crc64 c;
  c.update(path);
  c.update_byte(0);
  c.update_byte(static_cast<std::uint8_t>(v.type));
  c.update_u64_le(v.dims.size());
  for (const auto d : v.dims) c.update_u64_le(d);
  switch (v.type) {
    case ElementType::kFloat64:
      for (const double x : v.f64) c.update_u64_le(std::bit_cast<std::uint64_t>(x));
      break;
    case ElementType::kInt32:
      for (const std::int32_t x : v.i32) {
        const auto u = std::bit_cast<std::uint32_t>(x);
        for (int k = 0; k < 4; ++k) c.update_byte(static_cast<std::uint8_t>(u >> (8 * k)));
      }
      break;
    case ElementType::kUInt8:
      c.update(v.u8.data(), v.u8.size());
      break;
    case ElementType::kFloat32:
      for (const float x : v.f32) {
        const auto u = std::bit_cast<std::uint32_t>(x);
        for (int k = 0; k < 4; ++k) c.update_byte(static_cast<std::uint8_t>(u >> (8 * k)));
      }
      break;
  }
  return c.value();
}

std::uint64_t root_checksum(std::span<const std::pair<std::string, std::uint64_t>> datasets,
                            std::span<const std::pair<std::string, std::string>> attributes) {
  std::vector<const std::pair<std::string, std::uint64_t>*> ds;
  for (const auto& d : datasets) ds.push_back(&d);
  std::sort(ds.begin(), ds.end(), [](const auto* a, const auto* b) { return a->first < b->first; });
  std::vector<const std::pair<std::string, std::string>*> as;
  for (const auto& a : attributes) {
    if (a.first != "created_utc" && a.first != "checksum") as.push_back(&a);
  }
  std::sort(as.begin(), as.end(), [](const auto* a, const auto* b) { return a->first < b->first; });
  Crc64 c;
  for (const auto* d : ds) {
    c.update(d->first);
    c.update_byte(0);
    c.update_u64_le(d->second);
  }
  c.update_byte(1);
  for (const auto* a : as) {
    c.update(a->first);
    c.update_byte(0);
    c.update(a->second);
    c.update_byte(0);
  }
  return c.value();
}

std::string checksum_hex(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 15; k >= 0; --k) {
    s[static_cast<std::size_t>(k)] = kDigits[v & 0xFU];
    v >>= 4;
  }
  return s;
}

bool parse_checksum_hex(std::string_view text, std::uint64_t& out) noexcept {
  if (text.size() != 16) return false;
  std::uint64_t v = 0;
  for (const char ch : text) {
    int d = -1;
    if (ch >= '0' && ch <= '9') d = ch - '0';
    if (ch >= 'a' && ch <= 'f') d = ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') d = ch - 'A' + 10;
    if (d < 0) return false;
    v = (v << 4) | static_cast<std::uint64_t>(d);
  }
  out = v;
  return true;
}

}  // namespace ringguard::models
