// End-to-end protection of CAN payloads: CRC-8 SAE J1850 and a 4-bit alive counter.
//
// CRC-8 SAE J1850: polynomial 0x1D, initial value 0xFF, no reflection, final XOR 0xFF
// (check value over ASCII "123456789" is 0x4B). The alive counter counts 0…15 and wraps;
// a receiver accepts a frame whose counter advanced by 1…max_step (mod 16) and rejects a
// repeat or a larger jump.
//
// Pure functions, noexcept, no allocation: safe on the RT path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace ringguard::bus {

/// CRC-8 SAE J1850 over `bytes`.
[[nodiscard]] std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes) noexcept;

/// Next alive-counter value (0…15, wraps).
[[nodiscard]] constexpr std::uint8_t next_alive_counter(std::uint8_t counter) noexcept {
  return static_cast<std::uint8_t>((counter + 1U) & 0x0FU);
}

/// Outcome of checking a received alive counter against the last accepted one.
enum class CounterCheck : std::uint8_t {
  kOk = 0,        ///< advanced by 1: no frame lost
  kLost = 1,      ///< advanced by 2…max_step: frames lost but the stream is still trusted
  kRepeated = 2,  ///< same value as last time: a repeated (stale) frame, reject it
  kJump = 3,      ///< advanced by more than max_step: reject, resynchronise
};

/// Checks `received` (low 4 bits used) against `last_accepted`; `max_step` in 1…15.
[[nodiscard]] CounterCheck check_alive_counter(std::uint8_t last_accepted, std::uint8_t received,
                                               std::uint8_t max_step) noexcept;

}  // namespace ringguard::bus
