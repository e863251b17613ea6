// The test-cell session simulator behind `ringguard sim` (issue 9): the input streams a test
// cell sends the guard — encoder and speed, cylinder pressure, oil and coolant temperature,
// the measured bore film (LIF), the IR camera's zone temperatures — for named scenarios,
// with sensor and bus faults, as a session log (rt/session_log.hpp), a candump -L log of the
// DBC's input frames (bus/dbc/ringguard.dbc) or live on a CAN interface.
//
// Physics comes from outside the guard's reduced models, so the daemon is never tested
// against itself: the crank angle is the exact integral of the speed profile; the cylinder
// pressure is the motored polytropic compression of the scenario's intake (boost) pressure
// (models/cylinder_pressure.hpp — what a motored test cell's transducer reads; the guard
// models it only when no pressure is sent); the IR camera sees the full nonlinear 3-D FE of
// the sapphire wall (offline/thermal_fe.hpp) from the gas-side steady state, with the hot
// spot's heat flux on the bore, averaged over each camera zone with the camera's tributary
// weights and read with the configured camera noise. The guard's reduced sapphire model
// (offline/thermal_rom.hpp) is not used for the truth.
//
// Scenarios (scenarios() lists them with their defaults; every time is s from the session
// start; `event_s` is when the scenario's disturbance begins):
//   warmup       500 rpm for 2 s, ramp to 1500 rpm at 17 s, 2 PSI boost, oil 45 → 80 °C
//   boost8       1500 rpm at 8 PSI boost
//   starvation   1500 rpm, 2 PSI; the supplied film collapses 0.3 → 0.02 µm at event_s and
//                is restored 1.5 s later
//   hotspot      1500 rpm, 2 PSI, IR camera on; a hot spot on the bore at event_s
//   dropout      the oil temperature sensor stops sending at event_s
//   frozen       a speed ramp 1500 → 1000 rpm; the speed sensor freezes at event_s
//   nan          the oil temperature reads NaN from event_s
//   range        the oil temperature reads 200 °C (above its 180 °C range) from event_s
//   slip         the encoder's coupling slips from event_s: it reads 8 % slow
//   bus-lost     from event_s 10 % of the frames are lost for 1 s, then outage_s (30 ms) of
//                silence
//   bus-late     from event_s 5 % of the frames arrive 1.5 ms late (overtaken by the next)
//   bus-duplicate from event_s 5 % of the frames arrive twice
// Every scenario runs 1500 rpm at 2 PSI with oil at 80 °C unless it says otherwise.
//
// Offline code: allocates, throws std::invalid_argument naming a bad option.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ringguard/bus/candump_log.hpp"
#include "ringguard/models/engine_config.hpp"

namespace ringguard::sim {

struct ScenarioInfo {
  const char* name;
  const char* summary;
  double duration_s;  ///< default length
  double event_s;     ///< default start of the disturbance (< 0: none)
};
[[nodiscard]] std::span<const ScenarioInfo> scenarios() noexcept;

struct SimOptions {
  std::string scenario;
  double duration_s{0.0};           ///< ≤ 0: the scenario's default; else 0.1 … 3600 s
  double event_s{-1.0};             ///< < 0: the scenario's default; else < duration_s
  std::uint64_t seed{1};            ///< noise and fault draws (same seed: same session)
  double encoder_rate_hz{10000.0};  ///< TC_EngineState / encoder samples, 10 … 10000 Hz
                                    ///< (the shipped configs' crank channel goes stale
                                    ///< after 2 ms: 20 samples at 10 kHz)
  double speed_rate_hz{100.0};      ///< speed sensor samples, 1 … 10000 Hz (TC_EngineState
                                    ///< carries the newest)
  double pressure_rate_hz{1000.0};  ///< TC_Pressures, 0 (none) … 10000 Hz
  double fluids_rate_hz{10.0};      ///< oil and coolant, 1 … 1000 Hz
  double film_rate_hz{100.0};       ///< measured supplied film (LIF), 0 (none) … 1000 Hz
  double camera_rate_hz{25.0};      ///< IR frames when the scenario has the camera, 1 … 100
  double start_crank_deg{30.0};     ///< crank angle at t = 0, 0 … 720
  double hotspot_W_per_m2{1.5e5};   ///< the hot spot's heat flux into the bore, > 0
  double outage_s{0.03};            ///< bus-lost: the silence 1.5 s after the event (s)
  std::vector<double> reset_s;      ///< operator reset commands at these times (s)
  double keepalive_hz{0.0};         ///< operator keep-alive commands (TC_OperatorCommand,
                                    ///< code none; CAN only), 0 (none) … 1000 Hz; every
                                    ///< command's sequence is echoed in RG_GuardState, so
                                    ///< they time the input-frame → guard-frame latency
  /// Progress of long work (the FE of the hotspot scenario): short stage texts.
  std::function<void(const std::string&)> progress;
};

enum class FrameKind : std::uint8_t { kEngine, kSpeed, kPressure, kFluids, kIr, kFilm, kCommand };

/// One message of the test cell as measured, before bus faults.
struct SimFrame {
  std::int64_t time_ns{0};  ///< when measured and sent (session time)
  FrameKind kind{FrameKind::kEngine};
  double a{0.0};        ///< engine: crank (deg); pressure: crank (deg); fluids: oil (K);
                        ///< speed: unused (b: rpm);
                        ///< film: m; command: sequence
  double b{0.0};        ///< engine: speed (rpm); pressure: Pa; fluids: coolant (K);
                        ///< command: 1 reset, 0 keep-alive
  std::uint32_t ir{0};  ///< kIr: index into SimSession::ir_frames
};

/// The bus faults of a bus-* scenario, applied per transmitted frame when it is written out.
struct BusFaults {
  double from_s{-1.0}, to_s{-1.0};  ///< window of random faults (from < 0: none)
  double lost_probability{0.0};
  double late_probability{0.0};
  double late_s{0.0};
  double duplicate_probability{0.0};
  double outage_from_s{-1.0}, outage_to_s{-1.0};  ///< every frame lost in this window
  std::uint64_t seed{1};
};

struct SimEvent {
  double time_s;
  std::string what;
};

struct SimSession {
  std::string scenario;
  std::string description;
  double duration_s{0.0};
  double event_s{-1.0};
  std::vector<SimFrame> frames;                ///< time order
  std::vector<std::vector<double>> ir_frames;  ///< zone temperatures (K), camera zone order
  BusFaults faults;
  std::vector<SimEvent> events;  ///< what happens when (for reports / tests)
  /// The expected guard reaction, in words (the HIL test checks it).
  std::string expectation;
  // Hotspot truth (FE): hottest camera zone temperature at the event and at the end (K).
  int hotspot_zone{-1};
  double ir_zone_at_event_K{0.0}, ir_zone_at_end_K{0.0};
};

/// Builds a scenario's session for the engine `cfg` (validated; the hotspot needs a sapphire
/// cylinder). Throws std::invalid_argument naming a bad option or scenario.
[[nodiscard]] SimSession simulate(const models::EngineConfig& cfg, const SimOptions& options);

/// What a written-out session holds after the bus faults.
struct WriteCounts {
  std::size_t frames{0}, lost{0}, late{0}, duplicated{0};
};

/// The session-log text (rt/session_log.hpp): each frame as its samples, times as sent;
/// bus faults applied per frame (lost: left out; late: at its late arrival time, still
/// carrying its own value; duplicate: twice).
[[nodiscard]] std::string session_log_text(const SimSession& s, WriteCounts* counts = nullptr);

/// The DBC's input frames (TC_EngineState, TC_Pressures, TC_OilFilm, TC_Temperatures groups 0
/// and 1, TC_OperatorCommand) with alive counters and CRCs by bus/can_codec, times t0_ns +
/// session time, interface `iface`. Counters are given in measured order, before the faults:
/// a lost frame leaves a counter gap, a duplicate repeats its counter, a late frame keeps its
/// counter and arrives after its successor. IR frames are split into ⌈zones/3⌉ frames 50 µs
/// apart.
[[nodiscard]] std::vector<bus::LogRecord> can_records(const SimSession& s, std::int64_t t0_ns,
                                                      const std::string& iface,
                                                      WriteCounts* counts = nullptr);

/// A JSON summary: scenario, description, duration, events, expectation, counts.
[[nodiscard]] std::string summary_json(const SimSession& s, const WriteCounts& counts);

}  // namespace ringguard::sim
