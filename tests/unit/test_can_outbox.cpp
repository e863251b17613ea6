// The in-process loopback (bus/can_loopback.hpp), the controller-state rules
// (can_controller_state.hpp) and the outbox's ENOBUFS policy (can_outbox.hpp), checked by a
// receiver that decodes what actually arrived and runs its own counter check.
#include <gtest/gtest.h>

#include <vector>

#include "no_alloc.hpp"
#include "ringguard/bus/can_codec.hpp"
#include "ringguard/bus/can_loopback.hpp"
#include "ringguard/bus/can_outbox.hpp"

namespace {

using namespace ringguard::bus;

CanFrame data_frame(std::uint32_t can_id, std::uint8_t len = 2) {
  CanFrame f;
  f.can_id = can_id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0x10 + i);
  return f;
}

std::vector<TimedFrame> drain(CanLoopback& ep) {
  std::vector<TimedFrame> out;
  TimedFrame tf;
  while (ep.receive(tf) == RxStatus::kOk) out.push_back(tf);
  return out;
}

TEST(CanLoopback, EndpointsSeeEachOthersFramesNotTheirOwn) {
  CanLoopbackPair pair(8);
  pair.set_time_ns(1234);
  ASSERT_EQ(pair.a().send(data_frame(0x123)), TxStatus::kOk);
  ASSERT_EQ(pair.b().send(data_frame(0x456, 8)), TxStatus::kOk);
  const auto at_b = drain(pair.b());
  const auto at_a = drain(pair.a());
  ASSERT_EQ(at_b.size(), 1U);
  ASSERT_EQ(at_a.size(), 1U);
  EXPECT_EQ(at_b[0].frame, data_frame(0x123));
  EXPECT_EQ(at_b[0].time_ns, 1234);
  EXPECT_EQ(at_a[0].frame, data_frame(0x456, 8));
  TimedFrame tf;
  EXPECT_EQ(pair.a().receive(tf), RxStatus::kEmpty);
}

TEST(CanLoopback, CapacityFullGivesNoBuffersUntilRead) {
  CanLoopbackPair pair(3);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(pair.a().send(data_frame(0x100)), TxStatus::kOk);
  EXPECT_EQ(pair.a().send(data_frame(0x100)), TxStatus::kNoBuffers);
  EXPECT_EQ(pair.a().counters().tx_no_buffers, 1U);
  TimedFrame tf;
  ASSERT_EQ(pair.b().receive(tf), RxStatus::kOk);
  EXPECT_EQ(pair.a().send(data_frame(0x100)), TxStatus::kOk);
  EXPECT_EQ(pair.b().pending(), 3U);
}

TEST(CanLoopback, FiltersAndErrorMaskAsOnARawSocket) {
  CanLoopbackPair pair(16);
  const CanFilter filters[] = {exact_standard_filter(0x0A0), CanFilter{0x100, 0x7F0}};
  ASSERT_TRUE(pair.b().set_filters(filters));
  for (const std::uint32_t id : {0x0A0U, 0x0A1U, 0x100U, 0x10FU, 0x110U}) {
    ASSERT_EQ(pair.a().send(data_frame(id)), TxStatus::kOk);
  }
  ASSERT_EQ(pair.a().send(data_frame(0x0A0 | kCanRtrFlag, 0)), TxStatus::kOk);  // RTR: masked out
  ASSERT_EQ(pair.a().send(data_frame(0x0A0 | kCanEffFlag)), TxStatus::kOk);     // extended
  std::vector<std::uint32_t> got;
  for (const auto& tf : drain(pair.b())) got.push_back(tf.frame.can_id);
  EXPECT_EQ(got, (std::vector<std::uint32_t>{0x0A0, 0x100, 0x10F}));

  // Error frames pass by the error mask, not the id filters.
  EXPECT_TRUE(pair.b().inject(make_error_frame(kCanErrCrtl, kCanErrCrtlTxWarning)));
  pair.b().set_error_mask(kCanErrBusOff);
  EXPECT_FALSE(pair.b().inject(make_error_frame(kCanErrCrtl, kCanErrCrtlTxWarning)));
  EXPECT_TRUE(pair.b().inject(make_error_frame(kCanErrBusOff)));
  EXPECT_EQ(drain(pair.b()).size(), 2U);
  EXPECT_EQ(pair.b().controller_state(), ControllerState::kBusOff);
}

TEST(CanControllerState, ErrorFramesDriveTheState) {
  // By the rules of can_controller_state.hpp (ISO 11898-1 fault confinement as SocketCAN
  // reports it).
  auto s = ControllerState::kErrorActive;
  s = update_controller_state(s, make_error_frame(kCanErrCrtl, kCanErrCrtlRxWarning));
  EXPECT_EQ(s, ControllerState::kErrorWarning);
  s = update_controller_state(s, make_error_frame(kCanErrProt | kCanErrBusError));
  EXPECT_EQ(s, ControllerState::kErrorWarning);  // a bus error alone does not change it
  s = update_controller_state(
      s, make_error_frame(kCanErrCrtl, kCanErrCrtlTxPassive | kCanErrCrtlTxWarning));
  EXPECT_EQ(s, ControllerState::kErrorPassive);  // the worst bit wins
  s = update_controller_state(s, make_error_frame(kCanErrBusOff | kCanErrCrtl, kCanErrCrtlActive));
  EXPECT_EQ(s, ControllerState::kBusOff);
  s = update_controller_state(s, make_error_frame(kCanErrRestarted));
  EXPECT_EQ(s, ControllerState::kErrorActive);
  s = update_controller_state(s, make_error_frame(kCanErrCnt, 0, 100, 5));
  EXPECT_EQ(s, ControllerState::kErrorWarning);
  s = update_controller_state(s, make_error_frame(kCanErrCnt, 0, 5, 128));
  EXPECT_EQ(s, ControllerState::kErrorPassive);
  s = update_controller_state(s, make_error_frame(kCanErrCnt, 0, 95, 0));
  EXPECT_EQ(s, ControllerState::kErrorActive);
  s = update_controller_state(s, make_error_frame(kCanErrCrtl, kCanErrCrtlTxPassive));
  s = update_controller_state(s, make_error_frame(kCanErrCrtl, kCanErrCrtlActive));
  EXPECT_EQ(s, ControllerState::kErrorActive);
  // Not an error frame: unchanged.
  EXPECT_EQ(update_controller_state(ControllerState::kErrorPassive, data_frame(0x0A0)),
            ControllerState::kErrorPassive);

  ErrorFrameCounters c;
  count_error_frame(c, make_error_frame(kCanErrBusOff | kCanErrCrtl));
  count_error_frame(c, make_error_frame(kCanErrAck));
  count_error_frame(c, make_error_frame(kCanErrTrx));
  count_error_frame(c, data_frame(0x1));
  EXPECT_EQ(c.error_frames, 3U);
  EXPECT_EQ(c.bus_off, 1U);
  EXPECT_EQ(c.controller, 1U);
  EXPECT_EQ(c.no_ack, 1U);
  EXPECT_EQ(c.other, 1U);
}

// The controller side of the test: decodes what arrived, checks counters independently.
struct Controller {
  CounterMonitor guard_monitor{2};  // tolerates one deferred cycle (CanOutbox policy)
  std::vector<GuardStateMsg> guard;
  std::vector<CanStatus> guard_status;
  std::vector<std::uint32_t> telemetry_ids;

  void read(CanLoopback& ep) {
    for (const auto& tf : drain(ep)) {
      if (tf.frame.can_id == kIdGuardState) {
        GuardStateMsg m;
        const CanStatus s = decode_checked(tf.frame, m, guard_monitor);
        guard_status.push_back(s);
        if (is_accepted(s)) guard.push_back(m);
      } else {
        telemetry_ids.push_back(tf.frame.can_id);
      }
    }
  }
};

GuardStateMsg guard_state(CanLevel level, bool changed) {
  GuardStateMsg g;
  g.overall = level;
  g.level[0] = level;
  g.worst_quantity = level == CanLevel::kOk ? kNoQuantity : 0;
  g.changed = changed;
  return g;
}

void post_telemetry(CanOutbox& box) {
  HeartbeatMsg hb;
  hb.loop_state = CanLoopState::kActive;
  box.post(hb);
  FilmSummaryMsg fs;
  fs.film_ratio_min = 1.5;
  box.post(fs);
  box.post(SapphireRiskMsg{});
  box.post(SapphireThermalMsg{});
  box.post(WearMsg{});
}

TEST(CanOutbox, SendsInPriorityOrderWithCountersFromZero) {
  CanLoopbackPair pair(64);
  CanOutbox box(pair.a());
  Controller ctl;
  for (int cycle = 0; cycle < 20; ++cycle) {
    box.post(guard_state(CanLevel::kOk, false));
    post_telemetry(box);
    const FlushResult r = box.flush();
    EXPECT_TRUE(r.guard_attempted);
    EXPECT_EQ(r.guard_status, TxStatus::kOk);
    EXPECT_EQ(r.telemetry_sent, 5U);
    if (cycle == 0) {
      // Order of the first cycle as it arrived on the wire.
      std::vector<std::uint32_t> order;
      std::vector<TimedFrame> frames = drain(pair.b());
      for (const auto& f : frames) order.push_back(f.frame.can_id);
      EXPECT_EQ(order, (std::vector<std::uint32_t>{kIdGuardState, kIdHeartbeat, kIdFilmSummary,
                                                   kIdSapphireRisk, kIdSapphireThermal, kIdWear}));
      GuardStateMsg first;
      ASSERT_EQ(decode(frames[0].frame, first), CanStatus::kOk);
      EXPECT_EQ(first.counter, 0);  // the first frame carries 0
      for (const auto& f : frames) ASSERT_EQ(pair.b().inject(f.frame), true);
    }
    ctl.read(pair.b());
  }
  ASSERT_EQ(ctl.guard.size(), 20U);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(ctl.guard[i].counter, i % 16);
    EXPECT_EQ(ctl.guard_status[i], CanStatus::kOk);
  }
  EXPECT_EQ(box.counters().guard_sent, 20U);
  EXPECT_EQ(box.counters().telemetry_sent, 100U);
  EXPECT_EQ(box.counters().telemetry_dropped, 0U);
  EXPECT_EQ(box.next_counter(kIdGuardState), 20 % 16);
}

TEST(CanOutbox, NoBuffersDropsTelemetryAndDefersTheGuardFrameWithANewCounter) {
  // Capacity 3: the controller reads nothing in cycle 1, so the queue fills mid-cycle.
  CanLoopbackPair pair(3);
  CanOutbox box(pair.a());
  Controller ctl;

  // Cycle 0: guard OK + 5 telemetry into a queue of 3 → guard, heartbeat, film go out;
  // risk fails with kNoBuffers, thermal and wear are dropped behind it without a try.
  box.post(guard_state(CanLevel::kOk, false));
  post_telemetry(box);
  FlushResult r = box.flush();
  EXPECT_EQ(r.guard_status, TxStatus::kOk);
  EXPECT_EQ(r.telemetry_sent, 2U);
  EXPECT_EQ(r.telemetry_dropped, 3U);
  EXPECT_EQ(box.counters().dropped_by_slot[static_cast<int>(OutboxSlot::kSapphireRisk)], 1U);
  EXPECT_EQ(box.counters().dropped_by_slot[static_cast<int>(OutboxSlot::kWear)], 1U);
  EXPECT_EQ(pair.a().counters().tx_no_buffers, 1U);  // only one send was tried into the full queue

  // Cycle 1: the guard goes to ALARM while the queue is still full → kNoBuffers; the state
  // is kept pending; all telemetry of the cycle is dropped (no send tried).
  box.post(guard_state(CanLevel::kAlarm, true));
  post_telemetry(box);
  r = box.flush();
  EXPECT_TRUE(r.guard_attempted);
  EXPECT_EQ(r.guard_status, TxStatus::kNoBuffers);
  EXPECT_TRUE(box.guard_pending());
  EXPECT_EQ(r.telemetry_dropped, 5U);
  EXPECT_EQ(box.counters().guard_deferred, 1U);
  EXPECT_EQ(box.counters().telemetry_dropped, 8U);
  EXPECT_EQ(pair.a().counters().tx_no_buffers, 2U);

  // The controller reads now (frees the queue).
  ctl.read(pair.b());
  ASSERT_EQ(ctl.guard.size(), 1U);
  EXPECT_EQ(ctl.guard[0].overall, CanLevel::kOk);
  EXPECT_EQ(ctl.guard[0].counter, 0);

  // Cycle 2: nothing new posted for the guard — the pending ALARM goes out, with counter 2
  // (counter 1 was consumed by the failed attempt), so the controller sees one lost frame.
  r = box.flush();
  EXPECT_EQ(r.guard_status, TxStatus::kOk);
  EXPECT_FALSE(box.guard_pending());
  ctl.read(pair.b());
  ASSERT_EQ(ctl.guard.size(), 2U);
  EXPECT_EQ(ctl.guard[1].overall, CanLevel::kAlarm);
  EXPECT_TRUE(ctl.guard[1].changed);
  EXPECT_EQ(ctl.guard[1].counter, 2);
  EXPECT_EQ(ctl.guard_status[1], CanStatus::kFramesLost);  // a gap, never a repeat
  EXPECT_EQ(box.counters().guard_sent, 2U);

  // A strict receiver (max_step 1) would reject the deferred frame as skipped: the policy
  // needs max_step ≥ 2 on the controller side (documented in can_outbox.hpp).
  CounterMonitor strict;
  EXPECT_EQ(strict.check(0), CanStatus::kOk);
  EXPECT_EQ(strict.check(2), CanStatus::kCounterSkipped);
}

TEST(CanOutbox, PendingGuardStateTakesTheNewestPostAndKeepsTheChangeFlag) {
  CanLoopbackPair pair(8);
  CanOutbox box(pair.a());
  pair.a().fail_next_sends(2, TxStatus::kWouldBlock);
  box.post(guard_state(CanLevel::kWarn, true));
  EXPECT_EQ(box.flush().guard_status, TxStatus::kWouldBlock);
  box.post(guard_state(CanLevel::kShutdown, false));  // periodic post while still pending
  EXPECT_EQ(box.flush().guard_status, TxStatus::kWouldBlock);
  EXPECT_EQ(box.flush().guard_status, TxStatus::kOk);
  EXPECT_EQ(box.counters().guard_deferred, 2U);
  EXPECT_EQ(box.counters().guard_merged, 1U);
  const auto frames = drain(pair.b());
  ASSERT_EQ(frames.size(), 1U);
  GuardStateMsg m;
  ASSERT_EQ(decode(frames[0].frame, m), CanStatus::kOk);
  EXPECT_EQ(m.overall, CanLevel::kShutdown);  // the newest state
  EXPECT_TRUE(m.changed);                     // a change was never hidden
  EXPECT_EQ(m.counter, 2);                    // two attempts consumed 0 and 1
  // Nothing pending, nothing posted: a flush sends nothing.
  const FlushResult idle = box.flush();
  EXPECT_FALSE(idle.guard_attempted);
  EXPECT_EQ(drain(pair.b()).size(), 0U);
}

TEST(CanOutbox, HardFailuresAreCountedAndTheGuardStaysPending) {
  CanLoopbackPair pair(8);
  CanOutbox box(pair.a());
  pair.a().fail_next_sends(1, TxStatus::kDown);
  box.post(guard_state(CanLevel::kAlarm, true));
  box.post(WearMsg{});
  const FlushResult r = box.flush();
  EXPECT_EQ(r.guard_status, TxStatus::kDown);
  EXPECT_EQ(r.telemetry_dropped, 1U);  // behind the guard frame
  EXPECT_EQ(box.counters().send_failures, 1U);
  EXPECT_TRUE(box.guard_pending());
  box.post(WearMsg{});
  box.post(WearMsg{});  // superseded before its flush
  EXPECT_EQ(box.counters().telemetry_superseded, 1U);
  const FlushResult r2 = box.flush();
  EXPECT_EQ(r2.guard_status, TxStatus::kOk);
  EXPECT_EQ(r2.telemetry_sent, 1U);
  EXPECT_EQ(drain(pair.b()).size(), 2U);
}

TEST(CanOutbox, PostAndFlushAllocateNothing) {
  CanLoopbackPair pair(4);
  CanOutbox box(pair.a());
  TimedFrame tf;
  {
    ringguard::test::NoAllocationScope guard("CanOutbox post + flush");
    for (int i = 0; i < 200; ++i) {
      box.post(guard_state(CanLevel::kOk, false));
      post_telemetry(box);
      (void)box.flush();
      if (i % 3 == 0) {
        while (pair.b().receive(tf) == RxStatus::kOk) {
        }
      }
    }
  }
  EXPECT_GT(box.counters().telemetry_dropped, 0U);  // the loop did run into a full queue
}

}  // namespace
