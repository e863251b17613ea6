// Encoder and decoder of the bus/dbc/ringguard.dbc messages (can_messages.hpp), and the
// receiver-side E2E counter check.
//
// E2E scheme (every message):
//   byte 0 bits 0…3   alive counter, 0…15, +1 per transmission, wraps 15 → 0; the first
//                     frame a sender sends carries 0
//   byte 7            CRC-8 SAE J1850 (poly 0x1D, start value 0xFF, final XOR 0xFF, no
//                     reflection; e2e.hpp) over 9 bytes: the data ID low byte, the data ID
//                     high byte, then payload bytes 0…6. Data ID = the CAN identifier
//                     (e.g. 0x0A0 → 0xA0, 0x00). A frame of another message, or one with a
//                     flipped bit, fails the CRC.
//
// Encoding rules (all signals unsigned, Intel byte order, raw = round((v − offset)/factor)):
//   - NaN → the signal's invalid raw value (all ones); decoded back as NaN. Status kOk.
//   - a finite value (or ±inf) outside the signal's range is clamped to the range end and
//     the encoder returns kSaturated (the frame is valid and written). +inf risk index or
//     wear rate thus reads as the range maximum: fail toward alarm, never toward OK.
//   - the crank angle is periodic: wrapped modulo 720° (not saturation, status kOk).
//   - a code outside its value table: a guard level > 3 encodes as SHUTDOWN, regime,
//     node, criterion, status and quantity codes as their invalid code (kSaturated); an
//     unknown TemperatureGroup or OperatorCommandCode, or a first_index > 127, is not
//     encoded at all (kOutOfRange, frame untouched).
//   - reserved bits are sent as 0 and ignored on receive.
// Decoding checks, in this order; the first failure is returned:
//   kWrongId      not this message, or not a classic standard data frame (extended, RTR,
//                 error or FD frame) — outputs untouched
//   kWrongLength  len ≠ 8 — outputs untouched
//   kCrcMismatch  byte 7 ≠ CRC (above) — outputs untouched
//   kOutOfRange   CRC good, but some raw value is outside its signal's range and is not the
//                 invalid marker (or an unknown multiplexer / command / enum code): that
//                 field is set to its invalid value (NaN, the invalid code, kNone), every
//                 other field is decoded normally
//   kOk           every field decoded (NaN where the sender sent "invalid")
// decode() does not look at the alive counter (it only returns it in `counter`); a
// receiver puts CounterMonitor behind it, or calls decode_checked().
//
// Everything here is noexcept and allocation-free (usable on the RT path).
#pragma once

#include <cstdint>

#include "ringguard/bus/can_frame.hpp"
#include "ringguard/bus/can_messages.hpp"

namespace ringguard::bus {

/// Outcome of an encode, decode or counter check (what the outputs mean: see above).
enum class CanStatus : std::uint8_t {
  kOk = 0,           ///< done; every value in range
  kSaturated,        ///< encode: some value was clamped into its range; the frame is valid
  kWrongId,          ///< decode: another message or not a classic standard data frame
  kWrongLength,      ///< decode: payload length is not 8
  kCrcMismatch,      ///< decode: E2E CRC wrong — corrupted or misrouted; reject
  kOutOfRange,       ///< decode: some field out of range (set invalid); encode: not encoded
  kCounterRepeated,  ///< check: same counter as the last accepted frame — stale; reject
  kCounterSkipped,   ///< check: counter jumped by more than max_step — reject, resynchronise
  kFramesLost,       ///< check: counter advanced by 2…max_step — accepted, frames were lost
};
[[nodiscard]] const char* can_status_name(CanStatus s) noexcept;

/// Whether a decoded / checked frame may be used (kOk, kFramesLost; kOutOfRange frames are
/// authentic, their invalid fields are NaN — the caller decides, the input checks reject NaN).
[[nodiscard]] constexpr bool is_accepted(CanStatus s) noexcept {
  return s == CanStatus::kOk || s == CanStatus::kFramesLost;
}

/// CRC of the E2E scheme for payload `data` (bytes 0…6 used) of message `id`.
[[nodiscard]] std::uint8_t e2e_crc(std::uint32_t id, const std::uint8_t* data) noexcept;

// Encode: writes a whole frame (id, len 8, classic, data incl. counter and CRC).
CanStatus encode(const GuardStateMsg& m, CanFrame& f) noexcept;
CanStatus encode(const HeartbeatMsg& m, CanFrame& f) noexcept;
CanStatus encode(const FilmSummaryMsg& m, CanFrame& f) noexcept;
CanStatus encode(const SapphireRiskMsg& m, CanFrame& f) noexcept;
CanStatus encode(const SapphireThermalMsg& m, CanFrame& f) noexcept;
CanStatus encode(const WearMsg& m, CanFrame& f) noexcept;
CanStatus encode(const EngineStateMsg& m, CanFrame& f) noexcept;
CanStatus encode(const PressuresMsg& m, CanFrame& f) noexcept;
CanStatus encode(const OilFilmMsg& m, CanFrame& f) noexcept;
CanStatus encode(const TemperaturesMsg& m, CanFrame& f) noexcept;
CanStatus encode(const OperatorCommandMsg& m, CanFrame& f) noexcept;

// Decode: checks id, length, CRC and ranges (file comment), fills `m`.
CanStatus decode(const CanFrame& f, GuardStateMsg& m) noexcept;
CanStatus decode(const CanFrame& f, HeartbeatMsg& m) noexcept;
CanStatus decode(const CanFrame& f, FilmSummaryMsg& m) noexcept;
CanStatus decode(const CanFrame& f, SapphireRiskMsg& m) noexcept;
CanStatus decode(const CanFrame& f, SapphireThermalMsg& m) noexcept;
CanStatus decode(const CanFrame& f, WearMsg& m) noexcept;
CanStatus decode(const CanFrame& f, EngineStateMsg& m) noexcept;
CanStatus decode(const CanFrame& f, PressuresMsg& m) noexcept;
CanStatus decode(const CanFrame& f, OilFilmMsg& m) noexcept;
CanStatus decode(const CanFrame& f, TemperaturesMsg& m) noexcept;
CanStatus decode(const CanFrame& f, OperatorCommandMsg& m) noexcept;

/// The identifier a message struct travels under.
template <class Msg>
[[nodiscard]] constexpr std::uint32_t can_id_of() noexcept;
template <>
constexpr std::uint32_t can_id_of<GuardStateMsg>() noexcept {
  return kIdGuardState;
}
template <>
constexpr std::uint32_t can_id_of<HeartbeatMsg>() noexcept {
  return kIdHeartbeat;
}
template <>
constexpr std::uint32_t can_id_of<FilmSummaryMsg>() noexcept {
  return kIdFilmSummary;
}
template <>
constexpr std::uint32_t can_id_of<SapphireRiskMsg>() noexcept {
  return kIdSapphireRisk;
}
template <>
constexpr std::uint32_t can_id_of<SapphireThermalMsg>() noexcept {
  return kIdSapphireThermal;
}
template <>
constexpr std::uint32_t can_id_of<WearMsg>() noexcept {
  return kIdWear;
}
template <>
constexpr std::uint32_t can_id_of<EngineStateMsg>() noexcept {
  return kIdEngineState;
}
template <>
constexpr std::uint32_t can_id_of<PressuresMsg>() noexcept {
  return kIdPressures;
}
template <>
constexpr std::uint32_t can_id_of<OilFilmMsg>() noexcept {
  return kIdOilFilm;
}
template <>
constexpr std::uint32_t can_id_of<TemperaturesMsg>() noexcept {
  return kIdTemperatures;
}
template <>
constexpr std::uint32_t can_id_of<OperatorCommandMsg>() noexcept {
  return kIdOperatorCommand;
}

/// Receiver-side alive-counter check for one message stream (one CAN identifier).
///
/// The first frame after construction or reset() is accepted (kOk) and becomes the
/// reference. Then, with step = (received − reference) mod 16:
///   step 1               kOk, reference = received
///   step 2…max_step      kFramesLost (accepted), reference = received
///   step 0               kCounterRepeated: rejected, reference unchanged
///   step > max_step      kCounterSkipped: rejected; reference = received, so the stream
///                        resynchronises and the next frame in sequence is accepted
/// max_step 1 (the default) accepts only an unbroken sequence. A receiver that tolerates
/// the sender deferring a frame by n cycles (CanOutbox) needs max_step ≥ n + 1. Call
/// reset() after a reception timeout. Counters are kept for the caller's diagnostics.
class CounterMonitor {
 public:
  /// `max_step` in 1…14 (clamped into it).
  explicit CounterMonitor(std::uint8_t max_step = 1) noexcept;

  CanStatus check(std::uint8_t counter) noexcept;
  void reset() noexcept { has_reference_ = false; }

  [[nodiscard]] std::uint64_t accepted() const noexcept { return accepted_; }
  [[nodiscard]] std::uint64_t repeated() const noexcept { return repeated_; }
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_; }
  /// Frames missing in the accepted sequence (the sum of step − 1 over kFramesLost).
  [[nodiscard]] std::uint64_t lost() const noexcept { return lost_; }

 private:
  std::uint8_t max_step_;
  bool has_reference_{false};
  std::uint8_t reference_{0};
  std::uint64_t accepted_{0}, repeated_{0}, skipped_{0}, lost_{0};
};

/// decode() then, for an authentic frame (CRC good: kOk or kOutOfRange), the counter check.
/// Returns, first match wins: decode's rejection (kWrongId, kWrongLength, kCrcMismatch); the
/// counter's rejection (kCounterRepeated, kCounterSkipped: `m` untouched); kOutOfRange; the
/// counter's kOk / kFramesLost. The monitor only sees frames with a good CRC.
template <class Msg>
CanStatus decode_checked(const CanFrame& f, Msg& m, CounterMonitor& monitor) noexcept {
  Msg tmp{};
  const CanStatus s = decode(f, tmp);
  if (s != CanStatus::kOk && s != CanStatus::kOutOfRange) return s;
  const CanStatus c = monitor.check(tmp.counter);
  if (c == CanStatus::kCounterRepeated || c == CanStatus::kCounterSkipped) return c;
  m = tmp;
  return s == CanStatus::kOk ? c : s;
}

}  // namespace ringguard::bus
