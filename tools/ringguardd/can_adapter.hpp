// The daemon's CAN adapter (issues 8/9): the test cell's CAN inputs into the loop's mailbox
// and the guard's frames out, over SocketCAN (bus/socketcan.hpp) with the messages of
// bus/dbc/ringguard.dbc, mapped by rt/can_map.hpp.
//
//   receive thread  its own socket, filtered to the four input messages, error frames on:
//                   each frame decoded and checked (CRC, alive counter: steps of 1–2 accepted,
//                   so a sender deferring one frame is not rejected), mapped, published with
//                   the kernel's receive timestamp moved onto the loop's clock, and recorded
//                   (inputs.log); a rejected
//                   frame is counted and dropped — its channel goes stale in the loop and the
//                   guard fails safe; the controller state from error frames is kept
//   output thread   (the daemon's) posts RG_GuardState on every status record, the telemetry
//                   frames on every telemetry record, RG_Wear and RG_Heartbeat every 100 ms,
//                   and flushes the CanOutbox every cycle (its ENOBUFS policy: telemetry
//                   dropped and counted, the guard frame never dropped)
// The RT thread never touches a socket.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "ringguard/bus/can_codec.hpp"
#include "ringguard/bus/can_outbox.hpp"
#include "ringguard/bus/socketcan.hpp"
#include "ringguard/rt/can_map.hpp"
#include "ringguard/rt/clock.hpp"
#include "ringguard/rt/loop.hpp"
#include "session_record.hpp"

namespace ringguard::daemon {

struct CanAdapterCounters {
  std::uint64_t received{0}, accepted{0}, rejected{0}, samples{0};
};

class CanAdapter {
 public:
  CanAdapter(std::string interface, rt::Loop& loop, SessionRecord* record);
  ~CanAdapter();
  CanAdapter(const CanAdapter&) = delete;
  CanAdapter& operator=(const CanAdapter&) = delete;

  /// Opens both sockets. False with `error` (naming the interface and the reason).
  bool open(std::string& error);
  /// Starts the receive thread (until stop()).
  void start();
  void stop();

  // Output thread.
  void on_status(const rt::GuardStatus& s);
  void on_event(const rt::GuardEvent& e);
  void on_telemetry(const rt::Telemetry& t);
  void on_health(const rt::HealthRecord& h);
  /// Heartbeat and wear every 100 ms, then the outbox flush.
  void tick(std::int64_t now_ns);

  [[nodiscard]] CanAdapterCounters counters() const noexcept;
  [[nodiscard]] const bus::OutboxCounters& outbox_counters() const noexcept {
    return outbox_->counters();
  }
  [[nodiscard]] bus::ControllerState controller_state() const noexcept {
    return static_cast<bus::ControllerState>(state_.load(std::memory_order_relaxed));
  }

 private:
  void receive_loop();

  std::string interface_;
  rt::Loop& loop_;
  rt::WallClock clock_;  // the loop's clock (CLOCK_MONOTONIC)
  SessionRecord* record_;
  bus::SocketCan rx_, tx_;
  std::unique_ptr<bus::CanOutbox> outbox_;
  rt::CanInputMapper mapper_;
  std::array<bus::CounterMonitor, 5> monitors_;  // engine, pressures, temperatures, command,
                                                 // oil film
  std::array<rt::GuardReason, rt::kQuantityCount> last_reason_{};
  rt::HealthRecord health_{};
  rt::Telemetry last_telemetry_{};
  bool have_telemetry_{false};
  std::int64_t last_slow_ns_{0};
  std::int64_t realtime_offset_ns_{0};  // CLOCK_REALTIME − CLOCK_MONOTONIC at start()
  std::atomic<std::uint8_t> state_{0};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> received_{0}, accepted_{0}, rejected_{0}, samples_{0};
  std::thread thread_;
};

}  // namespace ringguard::daemon
