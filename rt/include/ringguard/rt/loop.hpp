// The fixed-step real-time loop (issue 7; ARCHITECTURE.md "The real-time loop"): inputs →
// crank-angle tracker → estimator (ring + bore state + sapphire thermal sub-step) → guard →
// output records into SPSC queues, on an injectable clock.
//
// Life cycle (LoopState):
//   configure(cfg, artefact_path)  kUnconfigured/kConfigured/kError → kConfigured or kError:
//       validates the configuration (models::validate, a sapphire cylinder is required),
//       loads and validates the artefact against its config hash (rt/artefact.hpp), builds the
//       ring model, the bore coupling and the composed estimator, the input reader, tracker,
//       guard, statistics and the output queues — every allocation of the loop's life. A
//       failure leaves kError with error() naming the cause; configure() may be called again.
//   activate()  kConfigured → kActive: resets the estimator state, the sapphire model to the
//       reference temperature, the tracker and guard, and takes the first deadline from the
//       clock (now + one period).
//   cycle()  kActive: one iteration — sleep to the deadline (absolute), step at the wake-up
//       time, statistics, next deadline by the overrun policy. run(stop) repeats cycle()
//       until `stop` is set (relaxed atomic load between steps).
//   deactivate()  kActive → kConfigured.
// The RT thread settings (SCHED_FIFO, affinity, mlockall, prefaulted stack) are applied by
// the thread that runs the loop, prepare_rt_thread() below; replay and tests run without.
//
// One step at wake-up time t (cycle(), step_at()):
//   1. InputReader::read(t) → the snapshot with each channel's status (rt/inputs.hpp);
//   2. CrankTracker::update; an invalid tracker on valid samples marks the crank-angle
//      channel kTrackerInvalid for the guard;
//   3. a new operator command: kResetGuard → Guard::reset (refused while a cause persists:
//      an event says so);
//   4. the estimator step (models::CylinderEstimator) when the tracker is valid, with the
//      measured Δt since the previous step's wake-up (the nominal period at the first),
//      the tracker's angle and speed, the cylinder pressure measured (channel valid: the
//      block's pair nearest the angle, interpolated between the two around it when they
//      bracket it) or modelled from the configuration (models/cylinder_pressure.hpp) —
//      Telemetry::pressure_source says which — the ring back pressure of the configuration,
//      and the measured supplied film (channel valid: the one value on every node) or the
//      bore state; a new valid IR frame goes with it (held by the estimator and folded into
//      the next thermal step as its Kalman correction, at most once per the artefact's
//      camera period: models/cylinder_estimator.hpp). Without a valid tracker nothing is stepped
//      (state held), the estimate is flagged invalid and the ring quantities go to the guard as NaN
//      (→ their invalid level); when the tracker is valid again the film history is reset (no
//      squeeze across the gap);
//   5. guard quantities: film ratio min_i h_i/σ; asperity share Σ F_asp / Σ (F_asp + F_hyd)
//      (0 without load); wear rate max_i V̇_i / b (bore wear volume rate per unit
//      circumference over the face width: m/s); sapphire surface temperature, |through-wall
//      ΔT|, stress ratio σ₁/σ_allowed and |heating rate| from the risk terms
//      (models/sapphire_risk.hpp), NaN while the thermal model's last status is a failure;
//      channel statuses; loop health from the statistics' escalation;
//   6. outputs: a Telemetry record every telemetry_period_s (whole steps), a GuardStatus on
//      every change of any quantity's level or latch and every status_period_s, a
//      HealthRecord every health_period_s; guard events as they happen. A full queue drops
//      the record and counts it (LoopCounters); the RT thread never waits.
// Steps 1–6 and cycle() are noexcept, allocate nothing, take no lock, log nothing and make
// no system call except the clock's (tests/unit/test_loop.cpp proves the first three).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ringguard/models/cylinder_estimator.hpp"
#include "ringguard/models/engine_config.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/rt/artefact.hpp"
#include "ringguard/rt/clock.hpp"
#include "ringguard/rt/crank_tracker.hpp"
#include "ringguard/rt/cycle_envelope.hpp"
#include "ringguard/rt/guard.hpp"
#include "ringguard/rt/inputs.hpp"
#include "ringguard/rt/loop_stats.hpp"
#include "ringguard/rt/spsc_queue.hpp"
#include "ringguard/rt/wear_state.hpp"

namespace ringguard::rt {

/// Most ring nodes a record carries (numerics.nodes_around ≤ 361).
inline constexpr std::size_t kMaxRingNodes = 361;

enum class LoopState : std::uint8_t { kUnconfigured = 0, kConfigured, kActive, kError };
[[nodiscard]] const char* loop_state_name(LoopState s) noexcept;

/// Where the step's cylinder pressure came from.
enum class PressureSource : std::uint8_t {
  kMeasured = 0,  ///< the cylinder-pressure channel (valid)
  kModelled,      ///< the configuration's model (channel absent, off or invalid)
};
[[nodiscard]] const char* pressure_source_name(PressureSource s) noexcept;

/// What the estimator did in a step.
enum class EstimateStatus : std::uint8_t {
  kOk = 0,           ///< stepped; every output valid
  kOutOfTableRange,  ///< stepped; a film or temperature left a table axis (extrapolated, valid)
  kNotConverged,     ///< stepped; some node's film solve did not converge (models::EstimatorStatus)
  kHeld,             ///< not stepped: the crank-angle tracker is invalid (state held)
  kEstimatorError,   ///< the estimator refused its inputs (nothing advanced)
};
[[nodiscard]] const char* estimate_status_name(EstimateStatus s) noexcept;

/// One telemetry record (published decimated: LoopConfig::telemetry_period_s).
struct Telemetry {
  std::uint64_t step{0};
  std::int64_t time_ns{0};  ///< the step's wake-up time on the loop's clock
  double crank_deg{0.0};
  double speed_rpm{0.0};
  TrackerStatus tracker{TrackerStatus::kNoSignal};
  EstimateStatus estimate{EstimateStatus::kHeld};
  PressureSource pressure_source{PressureSource::kModelled};
  double cylinder_pressure_Pa{0.0};
  std::uint16_t nodes{0};
  std::array<double, kMaxRingNodes> h_min_m{};       ///< first `nodes` used
  std::array<std::uint8_t, kMaxRingNodes> regime{};  ///< models::Regime per node
  double film_ratio_min{0.0};                        ///< min h/σ now (the guard judges the
                                                     ///< minimum over the last cycle)
  std::uint16_t film_ratio_node{0};
  double asperity_share{0.0};
  double friction_power_W{0.0};       ///< total over the ring
  double wear_rate_max_m_per_s{0.0};  ///< highest bore wear depth rate
  std::uint16_t wear_rate_node{0};
  double bore_wear_max_m{0.0};  ///< highest accumulated bore wear (since activate)
  // Sapphire (the reduced model, as of its last committed step).
  double surface_temperature_max_K{0.0};
  double through_wall_delta_K{0.0};
  double stress_ratio{0.0};
  double heating_rate_K_per_s{0.0};
  double risk_index{0.0};
  std::uint8_t risk_criterion{0};  ///< models::RiskCriterion
  std::int32_t risk_node{-1};      ///< FE node of the risk
  models::SapphireStatus thermal{models::SapphireStatus::kOk};
  std::uint64_t ir_corrections{0};  ///< IR frames folded into the thermal model so far
  models::SapphireStatus last_ir_correction{models::SapphireStatus::kOk};  ///< its status
  GuardLevel guard_level{GuardLevel::kOk};
};

/// The guard's state (on change and periodically).
struct GuardStatus {
  std::uint64_t step{0};
  std::int64_t time_ns{0};
  double crank_deg{0.0};
  GuardLevel overall{GuardLevel::kOk};
  std::array<GuardLevel, kQuantityCount> level{};
  std::array<bool, kQuantityCount> latched{};
  std::array<double, kAnalogCount> value{};  ///< the values the guard saw (NaN: invalid)
  std::array<ChannelStatus, kChannelCount> channel{};
  bool changed{false};  ///< sent because something changed (else periodic)
  ResetStatus last_reset{ResetStatus::kNothingLatched};  ///< of the newest reset command
  std::uint32_t last_command_sequence{0};
};

/// Loop statistics (periodically).
struct HealthRecord {
  std::uint64_t step{0};
  std::int64_t time_ns{0};
  LoopCounters loop;
  std::int64_t latency_p50_ns{0}, latency_p99_ns{0}, latency_max_ns{0};
  std::int64_t compute_p50_ns{0}, compute_p99_ns{0}, compute_max_ns{0};
  std::uint64_t telemetry_dropped{0}, status_dropped{0}, health_dropped{0}, events_dropped{0};
  std::uint64_t inputs_rejected{0};
  std::uint64_t commands_missed{0};
  bool escalated{false};
};

/// The loop's own counters (beside LoopStats' LoopCounters), since activate().
struct LoopOutputCounters {
  std::uint64_t steps{0};
  std::uint64_t estimator_steps{0};
  std::uint64_t held_steps{0};
  std::uint64_t not_converged_steps{0};
  std::uint64_t out_of_table_steps{0};
  std::uint64_t estimator_errors{0};
  std::uint64_t dt_clamped{0};  ///< steps whose measured Δt exceeded 0.1 s (clamped to it)
  std::uint64_t sleep_errors{0};
  std::uint64_t ir_frames{0};       ///< new valid IR frames handed to the estimator
  std::uint64_t ir_corrections{0};  ///< of them folded into a thermal step (camera period)
  std::uint64_t modelled_pressure_steps{0};
  std::uint64_t telemetry_dropped{0};
  std::uint64_t status_dropped{0};
  std::uint64_t health_dropped{0};
  std::uint64_t resets_accepted{0};
  std::uint64_t resets_refused{0};
};

/// Capacities of the output queues (records).
struct LoopQueueSizes {
  std::size_t telemetry{256};
  std::size_t status{256};
  std::size_t health{16};
  std::size_t events{1024};
};

/// Called after a step's work, before its end time is read (tests inject slow steps with a
/// simulated clock). Plain function pointer: no allocation.
using StepHook = void (*)(void* context, std::uint64_t step) noexcept;

class Loop {
 public:
  /// The clock must outlive the loop.
  explicit Loop(Clock& clock, LoopQueueSizes sizes = {});
  ~Loop();
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  /// Setup (allocates; file comment). True on success; false: state() kError, error() why.
  /// `config_hash` is the configuration's (tools/config config_hash): the artefact must
  /// have been made from it.
  bool configure(const models::EngineConfig& cfg, const std::string& config_hash,
                 const std::string& artefact_path);
  /// kConfigured → kActive: fresh estimator, tracker, guard and statistics (allocates: setup
  /// time, before the RT thread runs). False, nothing changed, in any other state.
  bool activate();
  /// kActive → kConfigured (false in any other state).
  bool deactivate() noexcept;
  /// A restored state (wear_state.hpp) into the fresh estimator: only when active and before
  /// the first cycle. False, nothing changed, with `error` set when the state does not fit
  /// (grid sizes, a bad value) or the loop is not in that state. The configuration hash is
  /// the caller's to check (wear_state_mismatch).
  bool restore_wear(const WearState& s, std::string& error);

  /// One iteration: sleep to the deadline, step, statistics (file comment). False when not
  /// active (nothing done).
  bool cycle() noexcept;
  /// cycle() until `stop` is true; returns the steps done.
  std::uint64_t run(const std::atomic<bool>& stop) noexcept;
  /// Cycles completed since activate(), readable from any thread (the watchdog's proof of
  /// progress).
  [[nodiscard]] std::uint64_t cycles_done() const noexcept {
    return cycles_done_.load(std::memory_order_relaxed);
  }
  /// Snapshots of the accumulated wear and running time for the state saver (one reader),
  /// refreshed by the RT thread continuously: kWearCopyPerStep values a step, so each
  /// published map was copied over the last ⌈(N·M + N)/kWearCopyPerStep⌉ steps (22 at
  /// 91 × 120: 2.2 ms) and no value in it is older than that; wear only grows, so a saved
  /// snapshot never over-states it.
  /// Only kept when asked for before activate() (a state saver exists): otherwise the step
  /// copies nothing.
  [[nodiscard]] WearSnapshots& wear_snapshots() noexcept { return wear_snapshots_; }
  void keep_wear_snapshots(bool on) noexcept { keep_wear_snapshots_ = on; }
  /// Engine running time (tracker valid, speed ≥ kRunningRpm), restored + this run (s).
  [[nodiscard]] double running_s() const noexcept { return running_s_; }
  static constexpr std::size_t kWearCopyPerStep = 512;

  [[nodiscard]] LoopState state() const noexcept { return state_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

  /// Where the bus threads publish the inputs (one writer per channel).
  [[nodiscard]] InputMailbox& mailbox() noexcept { return mailbox_; }
  /// The output queues (one consumer thread each).
  [[nodiscard]] SpscQueue<Telemetry>& telemetry_queue() noexcept { return *telemetry_q_; }
  [[nodiscard]] SpscQueue<GuardStatus>& status_queue() noexcept { return *status_q_; }
  [[nodiscard]] SpscQueue<HealthRecord>& health_queue() noexcept { return *health_q_; }
  [[nodiscard]] SpscQueue<GuardEvent>& event_queue() noexcept { return *event_q_; }

  void set_step_hook(StepHook hook, void* context) noexcept {
    hook_ = hook;
    hook_context_ = context;
  }

  // Read from the RT thread itself, or from another thread while it is not running (tests,
  // replay, after stop). guard(), stats() and input_counters() exist from the first
  // activate(); the others from configure().
  [[nodiscard]] const Telemetry& last_telemetry() const noexcept { return tel_; }
  [[nodiscard]] const Guard& guard() const noexcept { return *guard_; }
  [[nodiscard]] const LoopStats& stats() const noexcept { return *stats_; }
  [[nodiscard]] const LoopOutputCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const InputCounters& input_counters() const noexcept { return reader_->counters(); }
  [[nodiscard]] const InputSnapshot& inputs() const noexcept { return snap_; }
  [[nodiscard]] const models::CylinderEstimator& estimator() const noexcept { return *est_; }
  [[nodiscard]] const Artefact& artefact() const noexcept { return *artefact_; }
  [[nodiscard]] const models::EngineConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] std::int64_t next_deadline_ns() const noexcept { return deadline_ns_; }
  /// The estimator's bore coupling, from the artefact's /sapphire/drive (mesh z → bore z,
  /// the gas pattern input at its design value, the camera period); configured loops only.
  /// Its spans point into the artefact and this loop.
  [[nodiscard]] models::CylinderCouplingView coupling() const noexcept;
  /// Zones an IR frame carries (sapphire.ir_zones_around × ir_zones_axial; 0 with the
  /// channel off).
  [[nodiscard]] std::size_t ir_zone_count() const noexcept;
  /// Steps between telemetry / status / health records.
  [[nodiscard]] std::uint64_t telemetry_every_steps() const noexcept { return tel_every_; }

 private:
  void step_at(std::int64_t now_ns) noexcept;
  [[nodiscard]] double measured_pressure_Pa(double crank_deg, bool& ok) const noexcept;
  void fail(const std::string& why);
  void copy_wear_piece(std::int64_t now_ns) noexcept;

  Clock& clock_;
  LoopQueueSizes sizes_;
  LoopState state_{LoopState::kUnconfigured};
  std::string error_;
  models::EngineConfig cfg_;

  // Built by configure().
  std::unique_ptr<const Artefact> artefact_;
  std::unique_ptr<models::RingEstimatorModel> ring_model_;
  std::vector<double> grid_z_m_, fixed_flux_;  // the coupling's owned arrays
  std::unique_ptr<models::CylinderEstimator> est_;
  InputMailbox mailbox_;
  std::unique_ptr<InputReader> reader_;
  std::unique_ptr<CrankTracker> tracker_;
  std::unique_ptr<SpscQueue<GuardEvent>> event_q_;
  std::unique_ptr<SpscQueue<Telemetry>> telemetry_q_;
  std::unique_ptr<SpscQueue<GuardStatus>> status_q_;
  std::unique_ptr<SpscQueue<HealthRecord>> health_q_;
  std::unique_ptr<Guard> guard_;
  std::unique_ptr<LoopStats> stats_;
  std::vector<double> p_model_;             // modelled cylinder pressure at i·kModelStepDeg
  std::vector<double> supplied_;            // N: the measured supplied film
  std::vector<std::uint8_t> camera_valid_;  // all 1: every zone of a valid frame is used
  models::SapphireStatus last_correction_{models::SapphireStatus::kOk};
  double sigma_m_{0.0}, ring_width_m_{0.0};
  std::int64_t period_ns_{100000};
  std::uint64_t tel_every_{1}, status_every_{1}, health_every_{1};

  // Run state.
  InputSnapshot snap_;
  GuardInputs gin_;
  // The tribology quantities the guard judges: their worst over the last cycle.
  CycleEnvelope film_env_{Worst::kMin}, share_env_{Worst::kMax}, wear_env_{Worst::kMax};
  Telemetry tel_;
  GuardStatus status_;
  HealthRecord health_;
  LoopOutputCounters counters_;
  std::int64_t deadline_ns_{0};
  std::int64_t prev_wake_ns_{0};
  bool have_prev_wake_{false};
  bool was_held_{true};
  std::uint64_t step_{0};
  ResetStatus last_reset_{ResetStatus::kNothingLatched};
  std::uint32_t last_command_seq_{0};
  StepHook hook_{nullptr};
  void* hook_context_{nullptr};
  std::atomic<std::uint64_t> cycles_done_{0};
  WearSnapshots wear_snapshots_;
  std::size_t wear_copy_at_{0};  // next value of the snapshot being filled (bore, then ring)
  bool keep_wear_snapshots_{false};
  double running_s_{0.0};
};

/// What prepare_rt_thread() could do. Each false item has its reason in `warnings`.
struct RtThreadReport {
  bool fifo{false};           ///< SCHED_FIFO at the configured priority
  bool pinned{false};         ///< pinned to the configured CPU (false also when cpu = −1)
  bool memory_locked{false};  ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  bool stack_prefaulted{false};
  bool cpu_latency_held{false};  ///< /dev/cpu_dma_latency holds loop.cpu_dma_latency_us
  std::vector<std::string> warnings;
};

/// Applies the RT settings of `cfg` to the calling thread (setup time, before the loop's
/// first cycle): SCHED_FIFO at rt_priority, affinity to cpu (when ≥ 0), mlockall when
/// lock_memory, and touches `stack_bytes` of stack so that the step never faults a stack
/// page in; with cpu_dma_latency_us ≥ 0 it opens /dev/cpu_dma_latency and writes the value
/// (the PM QoS request lasts while the file stays open: it is kept open until the process
/// exits; a second call changes the value). Never fails: what is not permitted is a warning.
RtThreadReport prepare_rt_thread(const models::LoopConfig& cfg,
                                 std::size_t stack_bytes = std::size_t{256} * 1024);

}  // namespace ringguard::rt
