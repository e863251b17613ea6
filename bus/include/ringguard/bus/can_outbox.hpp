// The guard's CAN send scheduler: what goes out each cycle, with the alive counters and the
// explicit policy for a full transmit queue (ENOBUFS / EAGAIN).
//
// Use: post() the cycle's messages (newest value per message wins), then flush() once per
// cycle. flush() hands the frames to the transport in priority order — RG_GuardState first,
// then RG_Heartbeat, RG_FilmSummary, RG_SapphireRisk, RG_SapphireThermal, RG_Wear.
//
// Policy when send() fails:
//   - RG_GuardState is never dropped silently. The posted state stays pending and goes out
//     at the next flush() — with the newest state posted meanwhile (a newer post replaces a
//     pending one; its `changed` flag is OR-ed so a change is never hidden) and with a NEW
//     alive counter: the counter advances with every frame handed to send(), sent or not, so
//     the controller sees the deferred cycle as a gap (CounterMonitor kFramesLost with
//     max_step ≥ 2), never as a repeat. Each cycle it stays pending counts in
//     guard_deferred; a receiver that counts gaps knows how late the state was.
//   - Telemetry is dropped and counted (telemetry_dropped, per message in dropped_by_slot):
//     the frame that failed, and — once the queue is full (kNoBuffers, kWouldBlock) or the
//     guard frame could not go out — every further telemetry frame of that cycle without
//     trying it, so the next free queue slot goes to the guard frame.
//   - kNotSupported / kDown / kError count in send_failures as well; the guard frame stays
//     pending all the same.
// A telemetry message posted twice before a flush keeps the newer value
// (telemetry_superseded). post() and flush() are noexcept, allocate nothing, and call only
// CanTransport::send().
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "ringguard/bus/can_codec.hpp"
#include "ringguard/bus/can_transport.hpp"

namespace ringguard::bus {

/// Telemetry slots, in send order (index into OutboxCounters::dropped_by_slot).
enum class OutboxSlot : std::uint8_t {
  kHeartbeat = 0,
  kFilmSummary,
  kSapphireRisk,
  kSapphireThermal,
  kWear,
};
inline constexpr std::size_t kOutboxTelemetrySlots = 5;

struct OutboxCounters {
  std::uint64_t cycles{0};                ///< flush() calls
  std::uint64_t guard_sent{0};            ///< RG_GuardState frames accepted by the transport
  std::uint64_t guard_deferred{0};        ///< flushes whose guard frame failed (kept pending)
  std::uint64_t guard_merged{0};          ///< posts that replaced a still-pending guard state
  std::uint64_t telemetry_sent{0};        ///< telemetry frames accepted by the transport
  std::uint64_t telemetry_dropped{0};     ///< telemetry frames dropped (policy above)
  std::uint64_t telemetry_superseded{0};  ///< telemetry posts replaced before their flush
  std::uint64_t send_failures{0};         ///< sends failing with kNotSupported/kDown/kError
  std::array<std::uint64_t, kOutboxTelemetrySlots> dropped_by_slot{};
};

/// What one flush() did.
struct FlushResult {
  bool guard_attempted{false};           ///< a guard frame was pending and handed to send()
  TxStatus guard_status{TxStatus::kOk};  ///< its send status (when attempted)
  std::size_t telemetry_sent{0};
  std::size_t telemetry_dropped{0};
};

class CanOutbox {
 public:
  /// `transport` outlives the outbox. All alive counters start at 0.
  explicit CanOutbox(CanTransport& transport) noexcept : transport_(&transport) {}

  void post(const GuardStateMsg& m) noexcept;
  void post(const HeartbeatMsg& m) noexcept;
  void post(const FilmSummaryMsg& m) noexcept;
  void post(const SapphireRiskMsg& m) noexcept;
  void post(const SapphireThermalMsg& m) noexcept;
  void post(const WearMsg& m) noexcept;

  /// One cycle: sends what was posted (policy in the file comment).
  FlushResult flush() noexcept;

  [[nodiscard]] bool guard_pending() const noexcept { return guard_pending_; }
  /// The alive counter the next frame of message `id` will carry (0 for other ids).
  [[nodiscard]] std::uint8_t next_counter(std::uint32_t id) const noexcept;
  [[nodiscard]] const OutboxCounters& counters() const noexcept { return counters_; }

 private:
  template <class Msg>
  TxStatus send_one(Msg& m, std::size_t counter_index) noexcept;
  template <class Msg>
  void post_slot(Msg& member, OutboxSlot slot, const Msg& m) noexcept;

  CanTransport* transport_;
  // Alive counters: index 0 guard state, 1 + OutboxSlot for telemetry.
  std::array<std::uint8_t, 1 + kOutboxTelemetrySlots> counter_{};
  GuardStateMsg guard_{};
  bool guard_pending_{false};
  HeartbeatMsg heartbeat_{};
  FilmSummaryMsg film_{};
  SapphireRiskMsg risk_{};
  SapphireThermalMsg thermal_{};
  WearMsg wear_{};
  std::array<bool, kOutboxTelemetrySlots> posted_{};
  OutboxCounters counters_{};
};

}  // namespace ringguard::bus
