// The DDS bus seen by one process: publish the samples this endpoint writes, receive the
// ones it reads on a handler (issue 8; bus/README-dds.md). Two implementations behind the one
// interface, run through the same contract tests (tests/unit/test_dds_contract.cpp):
//   CycloneBus   (dds_cyclone.hpp)   Cyclone DDS 0.10: one participant, entities created in
//                                    the constructor, a publisher thread, a waitset thread;
//   LoopbackBus  (dds_loopback.hpp)  in process, no DDS: a LoopbackNetwork joins endpoints
//                                    and emulates the QoS that matter (keep last, transient
//                                    local, deadline, liveliness, matching).
//
// Publishing. publish() validates the sample (dds_messages.hpp validate), stamps engine_id
// and version, and copies it into the topic's bounded lock-free queue (capacity
// BusConfig::queue_capacity); the publisher thread writes it. It never blocks, takes no lock
// and performs no heap allocation — callable from any thread, several at once — so the
// daemon's drain thread can forward the RT thread's SPSC queues without ever stalling them.
// A full queue refuses the sample (kQueueFull) and counts it: the caller decides (telemetry:
// drop; guard status: the next periodic status repeats it).
//
// Receiving. The handler's on_*() are called on the bus's one receive thread (CycloneBus: a
// waitset thread, never a DDS listener), one call at a time, in arrival order per topic;
// they must return quickly (copy into a mailbox). A handler may publish; it must not create
// or destroy buses. After the bus's destructor returns the handler is never called again.
// Samples of another engine are filtered out unless BusConfig::all_engines (a fleet view).
// Received samples that fail validate() are dropped and counted (TopicCounters::rejected).
//
// Commands. A guard bus answers by itself, with a refused CommandAck, every command whose
// version differs from kCommandVersion (kUnsupportedVersion) or whose code is kNone
// (kUnknownCode); every other command goes to on_command() and the application must answer
// it with exactly one publish(CommandAck) carrying the command's sender_id and
// sequence_number.
#pragma once

#include <cstdint>
#include <initializer_list>

#include "ringguard/bus/dds_messages.hpp"

namespace ringguard::bus::dds {

/// A set of topics (bit i = Topic i).
class TopicSet {
 public:
  constexpr TopicSet() noexcept = default;
  constexpr TopicSet(std::initializer_list<Topic> topics) noexcept {
    for (Topic t : topics) bits_ |= bit(t);
  }
  [[nodiscard]] constexpr bool contains(Topic t) const noexcept { return (bits_ & bit(t)) != 0; }
  [[nodiscard]] constexpr bool empty() const noexcept { return bits_ == 0; }

 private:
  static constexpr std::uint16_t bit(Topic t) noexcept {
    return static_cast<std::uint16_t>(1U << static_cast<unsigned>(t));
  }
  std::uint16_t bits_{0};
};

/// The guard daemon writes its outputs and acks, reads engine state and commands.
inline constexpr TopicSet kGuardWrites{
    Topic::kRingFilm,    Topic::kWearState, Topic::kSapphireRisk, Topic::kLoopStatistics,
    Topic::kGuardStatus, Topic::kHeartbeat, Topic::kCommandAck};
inline constexpr TopicSet kGuardReads{Topic::kEngineState, Topic::kCommand};
/// The test-cell side (controller, operator console, fleet view): the mirror image.
inline constexpr TopicSet kCellWrites = kGuardReads;
inline constexpr TopicSet kCellReads = kGuardWrites;

/// One endpoint's settings. Checked by the bus constructors (std::invalid_argument naming
/// the field, the value and the accepted range).
struct BusConfig {
  /// This endpoint's engine, ≥ 1: a guard publishes as it; a cell bus feeds and commands it
  /// and, unless all_engines, receives only its samples.
  std::uint32_t engine_id{1};
  TopicSet writes{};
  TopicSet reads{};
  bool all_engines{false};  ///< receive every engine's samples (a fleet view)
  /// Telemetry-class deadline of RingFilm, WearState and SapphireRisk (writer offers it,
  /// reader requests it; a reader matches writers offering ≤ its own), 1 ms … 60 s; 0 = none
  /// (infinite). Default: 5 telemetry periods of 10 ms.
  std::int64_t telemetry_deadline_ns{50'000'000};
  /// The same for LoopStatistics, published far less often (health_period_s, 1 s).
  std::int64_t statistics_deadline_ns{5'000'000'000};
  /// The same for EngineState (the guard's input staleness as DDS sees it).
  std::int64_t input_deadline_ns{50'000'000};
  /// Heartbeat liveliness lease (manual by topic: every heartbeat write asserts it),
  /// 1 ms … 60 s; a reader declares the writer not alive after a lease without one.
  std::int64_t heartbeat_lease_ns{500'000'000};
  /// Slots of each topic's publish queue, 1 … 4096 (rounded up to a power of two).
  std::uint32_t queue_capacity{64};
  /// Command and CommandAck history (keep last, reliable), 1 … 256.
  std::uint32_t command_history{16};
};

/// The deadline (ns, 0 = none) a telemetry-class topic offers and requests under `cfg`
/// (EngineState: input_deadline_ns; LoopStatistics: statistics_deadline_ns; the others:
/// telemetry_deadline_ns); 0 for the other classes.
[[nodiscard]] std::int64_t deadline_ns(Topic t, const BusConfig& cfg) noexcept;

/// Guard-side and cell-side presets.
[[nodiscard]] BusConfig guard_bus_config(std::uint32_t engine_id) noexcept;
[[nodiscard]] BusConfig cell_bus_config(std::uint32_t engine_id) noexcept;
/// Throws std::invalid_argument naming the first bad field, its value and the range.
void check(const BusConfig& cfg);

/// What publish() did with a sample.
enum class PublishStatus : std::uint8_t {
  kOk = 0,     ///< queued; the publisher thread writes it
  kQueueFull,  ///< dropped: the topic's queue is full (counted: dropped_full)
  kNotWriter,  ///< dropped: this endpoint does not write the topic (BusConfig::writes)
  kInvalid,    ///< dropped: a field outside its range (validate; counted: refused_invalid)
  kStopped,    ///< dropped: the bus is shutting down
};
[[nodiscard]] const char* publish_status_name(PublishStatus s) noexcept;

/// Communication status (DDS status changes, as the receive thread saw them).
enum class BusEventKind : std::uint8_t {
  kPublicationMatched = 0,  ///< writer: `count` readers matched now (`change` since last)
  kSubscriptionMatched,     ///< reader: `count` writers matched now
  kDeadlineMissed,          ///< reader: an instance got no sample within the requested
                            ///< deadline; `count` = total misses so far, `change` new ones
  kLivelinessChanged,       ///< reader: `alive` writers alive, `not_alive` matched but lost
  kIncompatibleQos,         ///< reader or writer: a peer's QoS does not match; `count` total
  kSampleLost,              ///< reader: samples lost in transport (best effort), `count` total
  kSampleRejected,          ///< reader: a received sample failed validate(); `count` total
};
[[nodiscard]] const char* bus_event_kind_name(BusEventKind k) noexcept;

struct BusEvent {
  BusEventKind kind{BusEventKind::kPublicationMatched};
  Topic topic{Topic::kRingFilm};
  std::int32_t count{0};
  std::int32_t change{0};
  std::int32_t alive{0};
  std::int32_t not_alive{0};
};

/// Counters per topic since the bus was made (a snapshot).
struct TopicCounters {
  std::uint64_t queued{0};           ///< accepted by publish()
  std::uint64_t written{0};          ///< handed to DDS (dds_write succeeded) / delivered
  std::uint64_t dropped_full{0};     ///< publish() refused: queue full
  std::uint64_t refused_invalid{0};  ///< publish() refused: validate() failed
  std::uint64_t write_errors{0};     ///< dds_write failed (last_write_error holds why)
  std::int32_t last_write_error{0};  ///< DDS_RETCODE_* of the last failed dds_write
  std::uint64_t received{0};         ///< delivered to the handler
  std::uint64_t rejected{0};         ///< received, failed validate(): dropped
  std::uint64_t filtered{0};         ///< received for another engine: dropped
  std::uint64_t auto_acked{0};       ///< commands answered by the bus itself
  std::int32_t matched{0};           ///< peers matched now (writer: readers; reader: writers)
  std::int32_t alive_writers{0};     ///< reader, liveliness: writers alive now
  std::int32_t not_alive_writers{0};
  std::uint32_t deadline_missed{0};  ///< reader: total requested-deadline misses
  std::uint32_t incompatible_qos{0};
};

/// Receives samples and status events; called on the bus's receive thread (file comment).
/// Every function has an empty default: override the ones the endpoint reads.
class BusHandler {
 public:
  virtual ~BusHandler() = default;
  virtual void on_ring_film(const RingFilm&) noexcept {}
  virtual void on_wear_state(const WearState&) noexcept {}
  virtual void on_sapphire_risk(const SapphireRisk&) noexcept {}
  virtual void on_loop_statistics(const LoopStatistics&) noexcept {}
  virtual void on_guard_status(const GuardStatus&) noexcept {}
  virtual void on_heartbeat(const Heartbeat&) noexcept {}
  virtual void on_engine_state(const EngineState&) noexcept {}
  virtual void on_command(const Command&) noexcept {}
  virtual void on_command_ack(const CommandAck&) noexcept {}
  virtual void on_event(const BusEvent&) noexcept {}
};

class Bus {
 public:
  virtual ~Bus() = default;
  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // Non-blocking, lock-free, no heap allocation (file comment). Any thread.
  virtual PublishStatus publish(const RingFilm& m) noexcept = 0;
  virtual PublishStatus publish(const WearState& m) noexcept = 0;
  virtual PublishStatus publish(const SapphireRisk& m) noexcept = 0;
  virtual PublishStatus publish(const LoopStatistics& m) noexcept = 0;
  virtual PublishStatus publish(const GuardStatus& m) noexcept = 0;
  virtual PublishStatus publish(const Heartbeat& m) noexcept = 0;
  virtual PublishStatus publish(const EngineState& m) noexcept = 0;
  virtual PublishStatus publish(const Command& m) noexcept = 0;
  virtual PublishStatus publish(const CommandAck& m) noexcept = 0;

  /// Waits until every sample queued so far has been written (or failed), at most
  /// `timeout_ns`; true when it was. Not for the RT path (it sleeps).
  virtual bool flush(std::int64_t timeout_ns) noexcept = 0;

  /// A snapshot of one topic's counters. Any thread.
  [[nodiscard]] virtual TopicCounters counters(Topic t) const noexcept = 0;
  [[nodiscard]] virtual const BusConfig& config() const noexcept = 0;
};

}  // namespace ringguard::bus::dds
