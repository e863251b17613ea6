// The daemon's DDS adapter (issues 8/9): the guard's topics out and the test cell's inputs
// in, over Cyclone DDS (bus/dds_cyclone.hpp) on the shipped loopback configuration unless
// --dds-config names another, mapped by rt/dds_map.hpp.
//
//   output thread  (the daemon's) publishes ring film, wear state and sapphire risk on every
//                  telemetry record, the 15 guard-status instances on every status record,
//                  loop statistics on every health record, the heartbeat every 100 ms, and the
//                  acknowledgement of a command once a status record shows the loop saw it;
//                  publish() only queues (the bus's own publisher thread writes)
//   waitset thread (the bus's) delivers engine state and commands: into the mailbox when DDS
//                  is the input source, recorded (inputs.log); otherwise ignored (one writer
//                  per mailbox channel)
// The RT thread never touches DDS.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "ringguard/bus/dds_bus.hpp"
#include "ringguard/bus/dds_cyclone.hpp"
#include "ringguard/rt/clock.hpp"
#include "ringguard/rt/dds_map.hpp"
#include "ringguard/rt/loop.hpp"
#include "session_record.hpp"

namespace ringguard::daemon {

class DdsAdapter final : public bus::dds::BusHandler {
 public:
  DdsAdapter(rt::Loop& loop, SessionRecord* record, bool inputs);
  ~DdsAdapter() override;
  DdsAdapter(const DdsAdapter&) = delete;
  DdsAdapter& operator=(const DdsAdapter&) = delete;

  /// Creates the participant and every entity. False with `error`.
  bool open(std::uint32_t domain_id, std::uint32_t engine_id, const std::string& xml,
            const std::string& partition, std::string& error);
  void close();

  // Output thread.
  void on_status(const rt::GuardStatus& s);
  void on_event(const rt::GuardEvent& e);
  void on_telemetry(const rt::Telemetry& t);
  void on_health(const rt::HealthRecord& h);
  void tick(std::int64_t now_ns);

  // The bus's waitset thread.
  void on_engine_state(const bus::dds::EngineState& m) noexcept override;
  void on_command(const bus::dds::Command& m) noexcept override;

  [[nodiscard]] std::uint64_t inputs_received() const noexcept { return inputs_.load(); }
  [[nodiscard]] std::uint64_t acks_sent() const noexcept { return acks_; }

 private:
  rt::Loop& loop_;
  rt::WallClock clock_;  // the loop's clock (CLOCK_MONOTONIC), for input timestamps
  SessionRecord* record_;
  bool take_inputs_;
  std::unique_ptr<bus::dds::CycloneBus> bus_;
  std::array<bus::dds::GuardReason, rt::kQuantityCount> last_reason_{};
  std::int64_t last_heartbeat_ns_{0};
  std::uint64_t heartbeats_{0};
  rt::GuardLevel overall_{rt::GuardLevel::kOk};
  std::mutex pending_mutex_;  // the waitset thread sets, the output thread answers
  bool pending_{false};
  bus::dds::Command pending_command_{};
  std::uint64_t acks_{0};
  std::atomic<std::uint64_t> inputs_{0};
};

}  // namespace ringguard::daemon
