// rt's records onto the CAN messages of bus/dbc/ringguard.dbc, and the test cell's CAN
// inputs into the loop's mailbox (issue 8: "rt/ maps estimates to messages"; bus/ knows
// nothing of rt/ or models/). Called by the daemon's non-RT bus threads, never by the RT
// thread. No allocation, noexcept.
//
// Outputs:
//   RG_GuardState   from GuardStatus: the overall level, every quantity's level, "latched"
//                   when any quantity is latched, the worst quantity (the first of the
//                   highest level; none when all are OK) and the reason of its last change
//                   (the caller keeps the last GuardEvent reason per quantity), the last
//                   reset's status, the low byte of the last command sequence;
//   RG_FilmSummary  from Telemetry: minimum h/σ and its node, the thinnest film over the
//                   nodes, the asperity share, the friction power, the regime at that node;
//                   all NaN (invalid on the bus) while the estimate is held;
//   RG_SapphireRisk / RG_SapphireThermal / RG_Wear  from Telemetry;
//   RG_Heartbeat    from the loop state, the newest HealthRecord and the CAN controller.
// Inputs (timestamps: the loop clock's time of reception, taken by the caller):
//   TC_EngineState  → an encoder sample (crank angle) and a speed sample;
//   TC_Pressures    → a one-pair cylinder-pressure block at the newest crank angle received
//                     (none before the first engine state);
//   TC_OilFilm      → a measured supplied-film sample (LIF);
//   TC_Temperatures → group 0: oil and coolant samples; group 1: IR zones, assembled into a
//                     frame that is published when every zone 0 … zones−1 has arrived since
//                     the last one (a zone out of range or a restart at zone 0 with gaps
//                     starts over); group 2 (bore thermocouples): not used by the loop;
//   TC_OperatorCommand → reset → CommandCode::kResetGuard; the acknowledgements and the
//                     keep-alive → kNone (the sequence still advances).
// NaN physical values (the sender's "invalid") are passed on as NaN: the loop's input checks
// turn them into the channel's fail-safe.
#pragma once

#include <array>
#include <cstdint>

#include "ringguard/bus/can_messages.hpp"
#include "ringguard/rt/inputs.hpp"
#include "ringguard/rt/loop.hpp"

namespace ringguard::rt {

[[nodiscard]] bus::GuardStateMsg guard_state_message(
    const GuardStatus& s, const std::array<GuardReason, kQuantityCount>& last_reason) noexcept;
[[nodiscard]] bus::FilmSummaryMsg film_summary_message(const Telemetry& t) noexcept;
[[nodiscard]] bus::SapphireRiskMsg sapphire_risk_message(const Telemetry& t) noexcept;
[[nodiscard]] bus::SapphireThermalMsg sapphire_thermal_message(const Telemetry& t) noexcept;
[[nodiscard]] bus::WearMsg wear_message(const Telemetry& t, double ring_wear_max_m) noexcept;
[[nodiscard]] bus::HeartbeatMsg heartbeat_message(LoopState state, const HealthRecord& h,
                                                  bus::ControllerState can_state) noexcept;

/// What a CanInputMapper call published.
struct CanInputResult {
  std::uint8_t samples{0};  ///< samples written into the mailbox by this call
};

class CanInputMapper {
 public:
  /// `ir_zones`: the zones an IR frame carries (sapphire.ir_zones_around × ir_zones_axial,
  /// ≤ kMaxIrZones); 0: IR zones over CAN are ignored.
  explicit CanInputMapper(std::size_t ir_zones) noexcept;

  CanInputResult engine_state(const bus::EngineStateMsg& m, std::int64_t t_ns,
                              InputMailbox& mb) noexcept;
  CanInputResult pressures(const bus::PressuresMsg& m, std::int64_t t_ns,
                           InputMailbox& mb) noexcept;
  CanInputResult oil_film(const bus::OilFilmMsg& m, std::int64_t t_ns, InputMailbox& mb) noexcept;
  CanInputResult temperatures(const bus::TemperaturesMsg& m, std::int64_t t_ns,
                              InputMailbox& mb) noexcept;
  CanInputResult command(const bus::OperatorCommandMsg& m, std::int64_t t_ns,
                         InputMailbox& mb) noexcept;

  /// The samples published last (for the session record).
  [[nodiscard]] const EncoderSample& last_encoder() const noexcept { return encoder_; }
  [[nodiscard]] const ScalarSample& last_speed() const noexcept { return speed_; }
  [[nodiscard]] const PressureBlock& last_pressure() const noexcept { return pressure_; }
  [[nodiscard]] const ScalarSample& last_oil() const noexcept { return oil_; }
  [[nodiscard]] const ScalarSample& last_coolant() const noexcept { return coolant_; }
  [[nodiscard]] const ScalarSample& last_film() const noexcept { return film_; }
  [[nodiscard]] const IrFrame& last_ir() const noexcept { return ir_; }
  [[nodiscard]] const OperatorCommand& last_command() const noexcept { return command_; }
  /// IR frames published / assemblies abandoned (a gap or a zone out of range).
  [[nodiscard]] std::uint64_t ir_frames() const noexcept { return ir_frames_; }
  [[nodiscard]] std::uint64_t ir_restarts() const noexcept { return ir_restarts_; }

 private:
  std::size_t ir_zones_;
  bool have_angle_{false};
  double angle_deg_{0.0};
  EncoderSample encoder_{};
  ScalarSample speed_{}, oil_{}, coolant_{}, film_{};
  PressureBlock pressure_{};
  IrFrame assembling_{}, ir_{};
  std::size_t next_zone_{0};
  std::uint64_t ir_frames_{0}, ir_restarts_{0};
  OperatorCommand command_{};
};

}  // namespace ringguard::rt
