// rt's records onto the DDS topics of bus/idl/ringguard.idl (bus/dds_messages.hpp), and the
// test cell's DDS inputs into the loop's mailbox (issue 8: "rt/ maps estimates to
// messages"). Called by the daemon's non-RT threads only; no allocation, noexcept.
//
//   ringguard_ring_film      ← Telemetry: films and regimes of the first min(nodes, 91) nodes
//                              (node_count says how many; an engine with more nodes than the
//                              topic carries sends the first 91 — the CAN film summary and the
//                              guard still see all of them)
//   ringguard_wear_state     ← Telemetry
//   ringguard_sapphire_risk  ← Telemetry
//   ringguard_loop_statistics← HealthRecord
//   ringguard_guard_status   ← GuardStatus: one sample per quantity (15 keys), with the
//                              reason of its last change (the caller keeps them from the
//                              GuardEvents), its value (analog: the guard's input; channels
//                              and loop health: 1 invalid / 0 valid) and channel status
//   ringguard_heartbeat      ← the loop state and the overall level
//   ringguard_engine_state   → crank-angle, speed, oil and coolant samples and, when it
//                              carries pairs, a cylinder-pressure block (NaN passed on: the
//                              loop's checks make it the channel's fail-safe)
//   ringguard_command        → an operator command (reset → CommandCode::kResetGuard)
//   ringguard_command_ack    ← the loop's answer: GuardStatus::last_command_sequence and
//                              last_reset once the loop has seen the command
// Times: the loop clock's (ns) for outputs; inputs take the loop clock's time of reception.
#pragma once

#include <array>
#include <cstdint>

#include "ringguard/bus/dds_messages.hpp"
#include "ringguard/rt/inputs.hpp"
#include "ringguard/rt/loop.hpp"

namespace ringguard::rt {

void to_dds(const Telemetry& t, bus::dds::RingFilm& out) noexcept;
void to_dds(const Telemetry& t, bus::dds::WearState& out) noexcept;
void to_dds(const Telemetry& t, bus::dds::SapphireRisk& out) noexcept;
void to_dds(const HealthRecord& h, bus::dds::LoopStatistics& out) noexcept;
/// The IDL's reason of a guard event's reason (the same values; kNone is the IDL's own).
[[nodiscard]] bus::dds::GuardReason to_dds(GuardReason r) noexcept;
/// The sample of quantity `q` of a status record; `last_reason[q]`: the reason of q's last
/// GuardEvent (kNone before the first).
void to_dds(const GuardStatus& s, std::size_t q,
            const std::array<bus::dds::GuardReason, kQuantityCount>& last_reason,
            bus::dds::GuardStatus& out) noexcept;

/// The loop's samples of an EngineState received at `t_ns` (loop clock).
struct EngineStateSamples {
  EncoderSample crank;
  ScalarSample speed, oil, coolant;
  PressureBlock pressure;  ///< count 0: the sample carried no pairs
};
[[nodiscard]] EngineStateSamples from_dds(const bus::dds::EngineState& m,
                                          std::int64_t t_ns) noexcept;
/// Publishes them into the mailbox; returns the samples written (4, or 5 with pressure).
int publish(const EngineStateSamples& s, InputMailbox& mb) noexcept;
/// from_dds + publish.
int publish_engine_state(const bus::dds::EngineState& m, std::int64_t t_ns,
                         InputMailbox& mb) noexcept;
/// The loop-side command of a DDS command (its sequence made unique per sender is the
/// caller's business: the loop sees one stream of sequence numbers).
[[nodiscard]] OperatorCommand from_dds(const bus::dds::Command& m, std::int64_t t_ns) noexcept;
/// The acknowledgement of `command` once a status record shows the loop processed it
/// (s.last_command_sequence == loop_sequence).
[[nodiscard]] bus::dds::CommandAck command_ack(const bus::dds::Command& command,
                                               const GuardStatus& s) noexcept;

}  // namespace ringguard::rt
