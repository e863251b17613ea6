// Session logs and deterministic replay (issue 7 "Replay").
//
// A session log is the test cell's input streams as text, one sample per line, in time order:
//
//   ringguard-session 1
//   # comments and blank lines are ignored
//   <time_s> crank <deg>                      encoder sample, 0 ≤ θ < 720
//   <time_s> speed <rpm>
//   <time_s> pressure <deg> <Pa> [<deg> <Pa> …]  1 … 32 (crank angle, absolute pressure) pairs
//   <time_s> oil <K>
//   <time_s> coolant <K>
//   <time_s> ir <K> [<K> …]                   IR zone temperatures, 1 … 256, around-major
//   <time_s> film <m>                         measured supplied film
//   <time_s> command <sequence> reset         operator command (sequence ≥ 1)
//
// time_s is the sample's timestamp (s, on the session's own time line, ≥ 0, non-decreasing
// from line to line). Values are decimal numbers as strtod reads them; "nan" and "inf" are
// accepted on purpose (a faulty sensor is part of a session) — the loop's input checks judge
// them, not the reader. Anything else — an unknown channel, a missing or extra value, a
// count out of range, time running backwards, a negative time — is refused with the line
// number and what was expected; nothing of a refused file is used.
//
// Replay (replay_session): the loop runs step-locked on a SimulatedClock starting at the
// session's time 0: before each step every sample with time ≤ the step's deadline is
// published into the mailbox (in file order), then Loop::cycle(); after each step every
// output queue is drained into the sinks, so nothing is dropped and two runs give identical
// outputs (no wall clock anywhere: latency and compute time are 0 in simulated time).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ringguard/rt/inputs.hpp"
#include "ringguard/rt/loop.hpp"

namespace ringguard::rt {

enum class SessionChannel : std::uint8_t {
  kCrank = 0,
  kSpeed,
  kPressure,
  kOil,
  kCoolant,
  kIr,
  kFilm,
  kCommand,
};
[[nodiscard]] const char* session_channel_name(SessionChannel c) noexcept;

struct SessionEntry {
  std::int64_t time_ns{0};
  SessionChannel channel{SessionChannel::kCrank};
  std::uint32_t index{0};  ///< into the channel's vector of SessionLog
};

struct SessionLog {
  std::vector<SessionEntry> entries;  ///< file order (= time order)
  std::vector<EncoderSample> crank;
  std::vector<ScalarSample> scalar;  ///< speed, oil, coolant, film
  std::vector<PressureBlock> pressure;
  std::vector<IrFrame> ir;
  std::vector<OperatorCommand> command;
  [[nodiscard]] std::int64_t end_ns() const noexcept {
    return entries.empty() ? 0 : entries.back().time_ns;
  }
};

struct SessionLogResult {
  bool ok{false};
  std::string error;  ///< "<path>:<line>: …" when !ok
  SessionLog log;
};

/// Reads and checks a session log (format above). Never throws.
[[nodiscard]] SessionLogResult read_session_log(const std::string& path);
/// The same from text (`name` is used in messages).
[[nodiscard]] SessionLogResult parse_session_log(const std::string& text, const std::string& name);

/// The writer: the header line ("ringguard-session 1\n") and one line per sample, its time
/// taken as (sample.time_ns − origin_ns) s (negative times written as 0), every number as
/// %.17g (read back exactly; NaN and ±inf as "nan", "inf", "-inf"). A command that is not a
/// reset is written as a comment (the format has no other command).
[[nodiscard]] std::string session_log_header();
void append_session_line(std::string& out, std::int64_t origin_ns, const EncoderSample& s);
void append_session_line(std::string& out, std::int64_t origin_ns, SessionChannel scalar_channel,
                         const ScalarSample& s);  ///< speed, oil, coolant or film
void append_session_line(std::string& out, std::int64_t origin_ns, const PressureBlock& s);
void append_session_line(std::string& out, std::int64_t origin_ns, const IrFrame& s);
void append_session_line(std::string& out, std::int64_t origin_ns, const OperatorCommand& s);

/// The line of one entry of a log (the overloads above, by its channel).
void append_session_line(std::string& out, std::int64_t origin_ns, const SessionLog& log,
                         const SessionEntry& e);
/// Moves every sample of `log` (entries and samples alike) by `offset_ns` in time.
void shift_session_log(SessionLog& log, std::int64_t offset_ns) noexcept;

/// Publishes one entry into the mailbox.
void publish(const SessionLog& log, const SessionEntry& e, InputMailbox& mailbox) noexcept;

struct ReplaySinks {
  std::function<void(const Telemetry&)> telemetry;
  std::function<void(const GuardStatus&)> status;
  std::function<void(const HealthRecord&)> health;
  std::function<void(const GuardEvent&)> event;
  /// Called every `progress_every_steps` steps with (steps done, steps in all).
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  std::uint64_t progress_every_steps{10000};
};

struct ReplayResult {
  bool ok{false};
  std::string error;
  std::uint64_t steps{0};
  std::uint64_t samples_published{0};
};

/// Replays `log` through a configured loop whose clock is `clock` (at the session's time 0:
/// a fresh SimulatedClock), for `duration_s` (≤ 0: until the last sample plus one step).
/// Activates the loop (a fresh run) and deactivates it at the end.
ReplayResult replay_session(Loop& loop, SimulatedClock& clock, const SessionLog& log,
                            double duration_s, const ReplaySinks& sinks);

}  // namespace ringguard::rt
