// Input channels: a lock-free mailbox of the latest sample per channel, written by bus
// threads and read by the RT thread, and the per-channel checks (range, rate of change,
// staleness) that decide whether a channel is valid (issue 7; ARCHITECTURE.md "The real-time
// loop").
//
// The mailbox. Each channel is a LatestValue<T>: a sequence lock over atomic 64-bit words.
// One writer per channel (its bus thread) publishes whole samples; the reader (the RT thread)
// gets either a complete sample or none — never a torn mix of two — and never waits for the
// writer: it retries a bounded number of times and otherwise reports contention (the sample
// is then read again on the next step). The data words are std::atomic accessed relaxed and
// ordered by fences, so the protocol is free of data races in the C++ memory model.
//
// The checks (InputReader::read, RT side). Per channel (models::InputsConfig):
//   - a new sample is checked when it arrives: finite, min ≤ value ≤ max, and, when
//     max_rate_per_s > 0, |Δvalue|/Δt ≤ max_rate_per_s against the previous sample received
//     (accepted or not: a single spike fails on its way up and on its way back, a real step
//     fails once), with a timestamp later than the previous one and not further in the future
//     than stale_after_s;
//   - a sample that fails makes the channel invalid with the failure's status until a newer
//     sample passes; the values handed out stay those of the last accepted sample;
//   - the last accepted sample older than stale_after_s (now − its timestamp) makes a
//     required channel kStale; an optional one kAbsent (the loop falls back to its model).
// Operator commands are not checked: a new sequence number is a new command; a gap counts
// the commands overwritten before the RT thread saw them (the bus acknowledges the last one
// it processed, so the sender can repeat).
//
// Everything here except construction is noexcept, allocates nothing and takes no lock.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "ringguard/models/engine_config.hpp"

namespace ringguard::rt {

/// The monitored input channels (the guard has one validity quantity per channel).
enum class Channel : std::uint8_t {
  kCrankAngle = 0,      ///< encoder angle samples (deg, 0 … 720)
  kSpeed,               ///< engine speed (rpm)
  kCylinderPressure,    ///< crank-resolved cylinder pressure (Pa absolute)
  kOilTemperature,      ///< oil gallery temperature (K)
  kCoolantTemperature,  ///< coolant temperature (K)
  kIrZones,             ///< sapphire IR camera zone temperatures (K)
  kSuppliedFilm,        ///< measured supplied oil film (m), e.g. LIF
};
inline constexpr std::size_t kChannelCount = 7;
[[nodiscard]] const char* channel_name(Channel c) noexcept;

/// Validity of a channel after a read. kValid, kAbsent and kOff are not failures; every
/// other value is (is_invalid()).
enum class ChannelStatus : std::uint8_t {
  kValid = 0,       ///< last accepted sample fresh, every check passed
  kOff,             ///< channel mode off: not read; values meaningless
  kAbsent,          ///< optional channel without a fresh sample: use the model
  kNeverReceived,   ///< required channel, no sample yet
  kStale,           ///< required channel, last accepted sample older than stale_after_s
  kNotFinite,       ///< newest sample has a NaN / infinite value or timestamp
  kOutOfRange,      ///< newest sample outside [min, max] (or crank angle outside [0, 720))
  kRateExceeded,    ///< newest sample changed faster than max_rate_per_s
  kBadTimestamp,    ///< newest sample not later than the one before, or from the future
  kBadCount,        ///< array sample with a wrong element count (IR zones, pressure block)
  kTrackerInvalid,  ///< crank angle only: samples pass, the tracker cannot follow them
};
[[nodiscard]] const char* channel_status_name(ChannelStatus s) noexcept;
[[nodiscard]] constexpr bool is_invalid(ChannelStatus s) noexcept {
  return s != ChannelStatus::kValid && s != ChannelStatus::kAbsent && s != ChannelStatus::kOff;
}

// ---------------------------------------------------------------------------------------
// Samples (plain values; time_ns on the loop's clock, stamped by the bus adapter).

struct EncoderSample {
  std::int64_t time_ns{0};  ///< when the angle was measured (ns)
  double angle_deg{0.0};    ///< crank angle, 0 ≤ θ < 720 (deg, 0 = TDC intake)
};

struct ScalarSample {
  std::int64_t time_ns{0};  ///< when the value was measured (ns)
  double value{0.0};        ///< in the channel's unit (Channel)
};

/// Most (crank angle, pressure) pairs in one cylinder-pressure sample.
inline constexpr std::size_t kMaxPressureSamples = 32;
struct PressureBlock {
  std::int64_t time_ns{0};                                ///< of the newest pair (ns)
  std::uint32_t count{0};                                 ///< pairs used, 1 … 32
  std::array<double, kMaxPressureSamples> crank_deg{};    ///< 0 ≤ θ < 720 (deg)
  std::array<double, kMaxPressureSamples> pressure_Pa{};  ///< absolute (Pa)
};

inline constexpr std::size_t kMaxIrZones = models::kMaxOnlineIrZones;
struct IrFrame {
  std::int64_t time_ns{0};                   ///< frame time (ns)
  std::uint32_t count{0};                    ///< zones, = ir_zones_around × ir_zones_axial
  std::array<double, kMaxIrZones> zone_K{};  ///< zone mean temperatures (K), zone
                                             ///< row · ir_zones_around + column (the reduced
                                             ///< model's camera zone order)
};

enum class CommandCode : std::uint8_t {
  kNone = 0,
  kResetGuard,  ///< release latched SHUTDOWN levels (Guard::reset; refused while a cause persists)
};

struct OperatorCommand {
  std::int64_t time_ns{0};    ///< when it was received (ns)
  std::uint32_t sequence{0};  ///< increases by one per command from the sender (≥ 1)
  CommandCode code{CommandCode::kNone};
};

// ---------------------------------------------------------------------------------------
// The lock-free latest-value slot.

/// What LatestValue::read found.
enum class ReadStatus : std::uint8_t {
  kOk = 0,     ///< `out` holds a complete sample
  kEmpty,      ///< nothing written yet; `out` untouched
  kContended,  ///< the writer kept writing during every retry; `out` untouched
};

template <class T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "samples are plain values");

 public:
  /// Retries before read() reports kContended.
  static constexpr int kMaxReadTries = 16;

  /// Writer only (one thread per channel). Publishes a complete sample; never blocks.
  void write(const T& v) noexcept {
    Words w{};
    std::memcpy(w.data(), &v, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: a write is in progress
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(w[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Reader only. Copies the latest complete sample into `out` and its publication number
  /// (1 for the first write, +1 per write) into `version`.
  ReadStatus read(T& out, std::uint64_t& version) const noexcept {
    for (int attempt = 0; attempt < kMaxReadTries; ++attempt) {
      const std::uint64_t s0 = seq_.load(std::memory_order_acquire);
      if (s0 == 0) return ReadStatus::kEmpty;
      if ((s0 & 1U) != 0) continue;
      Words w{};
      for (std::size_t i = 0; i < kWords; ++i) w[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) != s0) continue;
      std::memcpy(static_cast<void*>(&out), w.data(), sizeof(T));
      version = s0 / 2;
      return ReadStatus::kOk;
    }
    return ReadStatus::kContended;
  }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;
  using Words = std::array<std::uint64_t, kWords>;
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

/// All channels' slots. Bus threads call the publish functions (one thread per channel);
/// the RT thread reads through an InputReader.
class InputMailbox {
 public:
  void publish_encoder(const EncoderSample& s) noexcept { encoder_.write(s); }
  void publish_speed(const ScalarSample& s_rpm) noexcept { speed_.write(s_rpm); }
  void publish_cylinder_pressure(const PressureBlock& b) noexcept { pressure_.write(b); }
  void publish_oil_temperature(const ScalarSample& s_K) noexcept { oil_.write(s_K); }
  void publish_coolant_temperature(const ScalarSample& s_K) noexcept { coolant_.write(s_K); }
  void publish_ir(const IrFrame& f) noexcept { ir_.write(f); }
  void publish_supplied_film(const ScalarSample& s_m) noexcept { film_.write(s_m); }
  void publish_command(const OperatorCommand& c) noexcept { command_.write(c); }
  /// The guard's CAN controller state (bus::ControllerState: 0 error active, 1 warning,
  /// 2 error-passive, 3 bus-off), written by the CAN receive thread, read by the RT thread.
  void publish_bus_state(std::uint8_t s) noexcept {
    bus_state_.store(s, std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint8_t bus_state() const noexcept {
    return bus_state_.load(std::memory_order_relaxed);
  }

 private:
  friend class InputReader;
  LatestValue<EncoderSample> encoder_;
  LatestValue<ScalarSample> speed_;
  LatestValue<PressureBlock> pressure_;
  LatestValue<ScalarSample> oil_;
  LatestValue<ScalarSample> coolant_;
  LatestValue<IrFrame> ir_;
  LatestValue<ScalarSample> film_;
  LatestValue<OperatorCommand> command_;
  std::atomic<std::uint8_t> bus_state_{0};
};

/// What the RT thread sees of the inputs after one read. Values are those of the last
/// accepted sample of each channel (meaningful only when its status is kValid; the caller
/// decides what to use otherwise, e.g. the modelled pressure when kAbsent).
struct InputSnapshot {
  std::array<ChannelStatus, kChannelCount> status{};  ///< per Channel
  std::array<bool, kChannelCount> fresh{};            ///< a new sample was accepted by this read
  EncoderSample encoder;
  ScalarSample speed_rpm;
  PressureBlock cylinder_pressure;
  ScalarSample oil_temperature_K;
  ScalarSample coolant_temperature_K;
  IrFrame ir;
  ScalarSample supplied_film_m;
  OperatorCommand command;           ///< the newest command seen
  bool command_new{false};           ///< `command` arrived since the previous read
  std::uint32_t commands_missed{0};  ///< sequence numbers skipped by this new command

  [[nodiscard]] ChannelStatus of(Channel c) const noexcept {
    return status[static_cast<std::size_t>(c)];
  }
};

/// Counters of an InputReader since construction.
struct InputCounters {
  std::array<std::uint64_t, kChannelCount> accepted{};   ///< samples that passed
  std::array<std::uint64_t, kChannelCount> rejected{};   ///< samples that failed a check
  std::array<std::uint64_t, kChannelCount> contended{};  ///< reads that gave up (retry next step)
  std::uint64_t commands{0};                             ///< new commands seen
  std::uint64_t commands_missed{0};                      ///< sequence numbers never seen
};

/// The RT side: reads every channel's slot, checks new samples and ages, keeps the last
/// accepted values. Construct at configure time (copies the limits); read() every step.
class InputReader {
 public:
  /// `cfg` must be validated (models::validate); `ir_zones` is the zone count an IR frame
  /// must carry (sapphire.ir_zones_around × ir_zones_axial, ≤ kMaxIrZones; 0 with the channel
  /// off). The crank-angle channel is required, range [0, 720), no rate check (the tracker
  /// judges its motion), stale after inputs.crank_angle.stale_after_s.
  InputReader(const InputMailbox& mailbox, const models::InputsConfig& cfg,
              std::size_t ir_zones) noexcept;

  /// Reads all channels at time `now_ns` into `out` (which keeps the previous values for
  /// channels without a new accepted sample: pass the same snapshot every step). Performs no
  /// heap allocation, takes no lock, never blocks.
  void read(std::int64_t now_ns, InputSnapshot& out) noexcept;

  [[nodiscard]] const InputCounters& counters() const noexcept { return counters_; }

 private:
  struct Limits {
    models::InputMode mode{models::InputMode::kRequired};
    double min{0.0};
    double max{0.0};
    bool max_inclusive{true};
    double max_rate_per_s{0.0};
    std::int64_t stale_ns{0};
  };
  // Per channel: the newest sample's verdict and the timestamps the checks need.
  struct Track {
    std::uint64_t version{0};          // last publication number read
    bool received{false};              // a sample was read (accepted or not)
    std::int64_t received_time_ns{0};  // timestamp of the last sample read
    bool accepted_any{false};
    std::int64_t accepted_time_ns{0};                    // timestamp of the last accepted sample
    ChannelStatus sample_status{ChannelStatus::kValid};  // verdict on the newest sample
  };

  // Verdict on one value against the channel's limits (rate against `prev` over dt_s).
  [[nodiscard]] ChannelStatus check_value(const Limits& l, double v, bool have_prev, double prev,
                                          double dt_s) const noexcept;
  [[nodiscard]] ChannelStatus check_time(const Limits& l, const Track& t, std::int64_t time_ns,
                                         std::int64_t now_ns) const noexcept;
  [[nodiscard]] ChannelStatus status_of(Channel c, std::int64_t now_ns) const noexcept;

  template <class T, class Check>
  void read_channel(Channel c, const LatestValue<T>& slot, T& scratch, T& accepted,
                    std::int64_t now_ns, InputSnapshot& out, Check&& check) noexcept;

  const InputMailbox* mailbox_;
  std::array<Limits, kChannelCount> limits_{};
  std::size_t ir_zones_;
  std::array<Track, kChannelCount> track_{};
  // The newest sample received (accepted or not): the reference of the rate checks.
  ScalarSample last_speed_;
  ScalarSample last_oil_;
  ScalarSample last_coolant_;
  ScalarSample last_film_;
  IrFrame last_ir_;
  // Scratch buffers for the samples being read (members, so read() uses no stack for the
  // 2 KiB IR frame twice over).
  EncoderSample in_encoder_;
  ScalarSample in_scalar_;
  PressureBlock in_pressure_;
  IrFrame in_ir_;
  std::uint64_t command_version_{0};
  std::uint32_t command_sequence_{0};
  InputCounters counters_;
};

}  // namespace ringguard::rt
