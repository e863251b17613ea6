#include "ringguard/bus/e2e.hpp"

#include <array>

namespace ringguard::bus {

namespace {
constexpr std::array<std::uint8_t, 256> make_table() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    auto c = static_cast<std::uint8_t>(i);
    for (int bit = 0; bit < 8; ++bit) {
      c = static_cast<std::uint8_t>((c & 0x80U) != 0 ? (c << 1) ^ 0x1DU : (c << 1));
    }
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint8_t, 256> kTable = make_table();
}  // namespace

std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes) noexcept {
  std::uint8_t crc = 0xFF;
  for (const std::uint8_t b : bytes) crc = kTable[crc ^ b];
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

CounterCheck check_alive_counter(std::uint8_t last_accepted, std::uint8_t received,
                                 std::uint8_t max_step) noexcept {
  const unsigned step = (static_cast<unsigned>(received) - last_accepted) & 0x0FU;
  if (step == 0) return CounterCheck::kRepeated;
  if (step == 1) return CounterCheck::kOk;
  if (step <= max_step) return CounterCheck::kLost;
  return CounterCheck::kJump;
}

}  // namespace ringguard::bus
