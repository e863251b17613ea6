// Test support for the DDS bus (issue 8): deterministic samples, a recording handler with
// bounded waits, unique ids per test process, and a child process with pipes for the
// cross-process tests (tests/helpers/dds_peer.cpp is the child).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "ringguard/bus/dds_bus.hpp"

namespace ringguard::test::dds {

using namespace ringguard::bus::dds;  // NOLINT(google-build-using-namespace): test support

// ---- samples, a pure function of their sequence number (sender and receiver agree) ----
[[nodiscard]] RingFilm ring_film(std::uint64_t seq);
[[nodiscard]] WearState wear_state(std::uint64_t seq);
[[nodiscard]] SapphireRisk sapphire_risk(std::uint64_t seq);
[[nodiscard]] LoopStatistics loop_statistics(std::uint64_t seq);
[[nodiscard]] Heartbeat heartbeat(std::uint64_t seq);
[[nodiscard]] EngineState engine_state(std::uint64_t seq);
/// Quantity q in round r (1, 2, …): values change every round.
[[nodiscard]] GuardStatus guard_status(GuardQuantity q, std::uint32_t round);
[[nodiscard]] Command command(std::uint32_t sender, std::uint32_t seq);
/// The rule the test guards answer by: odd sequence numbers accepted, even refused.
[[nodiscard]] CommandAck answer(const Command& c);

/// What the receiver sees: the sample with the sender's engine_id and the topic version.
template <class M>
[[nodiscard]] M stamped(M m, std::uint32_t engine_id) {
  m.engine_id = engine_id;
  m.version = TopicOf<M>::kVersion;
  return m;
}

/// The timing every DDS test endpoint uses (test and peer must agree for the QoS to match):
/// generous against a loaded 2-core machine, short enough for tests of a few seconds.
inline constexpr std::int64_t kTestDeadlineNs = 100'000'000;  // telemetry and input deadline
inline constexpr std::int64_t kTestLeaseNs = 300'000'000;     // heartbeat lease
[[nodiscard]] inline BusConfig with_test_timing(BusConfig c) {
  c.telemetry_deadline_ns = kTestDeadlineNs;
  c.input_deadline_ns = kTestDeadlineNs;
  c.statistics_deadline_ns = kTestDeadlineNs;
  c.heartbeat_lease_ns = kTestLeaseNs;
  return c;
}

/// An engine id and a DDS partition no other process on this host uses now.
[[nodiscard]] std::uint32_t unique_engine_id();
[[nodiscard]] std::string unique_partition();

/// Records everything the bus delivers (thread-safe); optionally answers commands by
/// answer() through `responder`.
class Recorder : public BusHandler {
 public:
  void answer_commands_with(Bus* responder) {
    std::lock_guard<std::mutex> lock(mu_);
    responder_ = responder;
  }

  void on_ring_film(const RingFilm& m) noexcept override { add(films_, m); }
  void on_wear_state(const WearState& m) noexcept override { add(wear_, m); }
  void on_sapphire_risk(const SapphireRisk& m) noexcept override { add(risk_, m); }
  void on_loop_statistics(const LoopStatistics& m) noexcept override { add(stats_, m); }
  void on_guard_status(const GuardStatus& m) noexcept override { add(status_, m); }
  void on_heartbeat(const Heartbeat& m) noexcept override { add(heartbeats_, m); }
  void on_engine_state(const EngineState& m) noexcept override { add(engine_, m); }
  void on_command(const Command& m) noexcept override;
  void on_command_ack(const CommandAck& m) noexcept override { add(acks_, m); }
  void on_event(const BusEvent& e) noexcept override { add(events_, e); }

  template <class M>
  [[nodiscard]] std::vector<M> samples() const {
    std::lock_guard<std::mutex> lock(mu_);
    return list<M>();
  }
  [[nodiscard]] std::vector<BusEvent> events() const {
    std::lock_guard<std::mutex> lock(mu_);
    return events_;
  }
  template <class M>
  [[nodiscard]] std::size_t count() const {
    std::lock_guard<std::mutex> lock(mu_);
    return list<M>().size();
  }
  [[nodiscard]] std::size_t count_events(BusEventKind k, Topic t) const;

  /// Waits until pred() (evaluated under no lock) holds, re-checking on every delivery and
  /// every 10 ms; false after `timeout`.
  bool wait_until(const std::function<bool()>& pred,
                  std::chrono::milliseconds timeout = std::chrono::seconds(10)) const;

 private:
  template <class V, class M>
  void add(V& v, const M& m) noexcept {
    {
      std::lock_guard<std::mutex> lock(mu_);
      v.push_back(m);
    }
    cv_.notify_all();
  }
  template <class M>
  const std::vector<M>& list() const {
    if constexpr (std::is_same_v<M, RingFilm>) return films_;
    if constexpr (std::is_same_v<M, WearState>) return wear_;
    if constexpr (std::is_same_v<M, SapphireRisk>) return risk_;
    if constexpr (std::is_same_v<M, LoopStatistics>) return stats_;
    if constexpr (std::is_same_v<M, GuardStatus>) return status_;
    if constexpr (std::is_same_v<M, Heartbeat>) return heartbeats_;
    if constexpr (std::is_same_v<M, EngineState>) return engine_;
    if constexpr (std::is_same_v<M, Command>) return commands_;
    if constexpr (std::is_same_v<M, CommandAck>) return acks_;
  }

  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  Bus* responder_{nullptr};
  std::vector<RingFilm> films_;
  std::vector<WearState> wear_;
  std::vector<SapphireRisk> risk_;
  std::vector<LoopStatistics> stats_;
  std::vector<GuardStatus> status_;
  std::vector<Heartbeat> heartbeats_;
  std::vector<EngineState> engine_;
  std::vector<Command> commands_;
  std::vector<CommandAck> acks_;
  std::vector<BusEvent> events_;
};

/// Polls pred() every 5 ms up to `timeout`.
bool eventually(const std::function<bool()>& pred,
                std::chrono::milliseconds timeout = std::chrono::seconds(10));

/// A child program with its stdin and stdout on pipes (posix_spawn). The destructor closes
/// stdin, waits up to 10 s and only then kills the child (by its pid).
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The next line of its stdout (without '\n'), or nullopt after `timeout` or at EOF.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  /// Reads lines until one equals `line` (true) or the timeout / EOF (false).
  bool expect_line(const std::string& line, std::chrono::milliseconds timeout,
                   std::vector<std::string>* seen = nullptr);
  void write_line(const std::string& line);
  void close_stdin();
  /// The exit status (waitpid status) after closing stdin, or nullopt after `timeout`.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);

 private:
  pid_t pid_{-1};
  int in_fd_{-1};   // its stdin (we write)
  int out_fd_{-1};  // its stdout (we read)
  std::string buffer_;
  bool exited_{false};
  int status_{0};
};

}  // namespace ringguard::test::dds
