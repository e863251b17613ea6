// The Bus contract (issue 8), run on both transports with the same calls: the in-process
// LoopbackBus and the CycloneBus (two participants in this process on one Cyclone domain,
// loopback configuration). What each test checks would fail if the feature were broken:
// samples arrive equal to what was sent (stamped with the sender's engine and the topic
// version); a late joiner gets the newest GuardStatus of all 15 keys and nothing older; a
// silent topic reports requested-deadline misses; a silent heartbeat writer goes not-alive and
// comes back with its next heartbeat; every command gets an ack with its sequence number;
// other engines are filtered; incompatible QoS does not match; publish() refuses what it
// must and never allocates.
//
// Cyclone tests take their domain id from kDomains (one per test, so that ctest's parallel
// processes never share one) and a partition unique to the process (so that two test runs
// on the host — another build tree, the ASan build — never match each other).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include "dds_support.hpp"
#include "no_alloc.hpp"
#include "ringguard/bus/dds_cyclone.hpp"
#include "ringguard/bus/dds_loopback.hpp"

namespace {

using namespace ringguard::test::dds;  // NOLINT(google-build-using-namespace)
using std::chrono::milliseconds;

// One Cyclone domain id per test (the loopback needs none).
constexpr std::pair<const char*, std::uint32_t> kDomains[] = {
    {"EveryTopicArrivesEqualToWhatWasSent", 150},
    {"LateJoinerGetsNewestGuardStatusOfAllKeys", 151},
    {"SilentTopicReportsDeadlineMisses", 152},
    {"SilentHeartbeatWriterLosesLiveliness", 153},
    {"EveryCommandIsAcknowledgedWithItsSequence", 154},
    {"OtherEnginesAreFilteredUnlessAllEngines", 155},
    {"IncompatibleQosDoesNotMatch", 156},
    {"PublishRefusesWhatItMust", 157},
    {"PublishDoesNotAllocate", 158},
};

std::uint32_t domain_for_current_test() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  for (const auto& [test, id] : kDomains) {
    if (name == test) return id;
  }
  ADD_FAILURE() << "test " << name << " has no domain id in kDomains";
  return 199;
}

struct LoopbackTransport {
  static constexpr const char* kName = "loopback";
  LoopbackNetwork net;
  std::unique_ptr<Bus> make(const BusConfig& cfg, BusHandler& h) {
    return std::make_unique<LoopbackBus>(net, cfg, h);
  }
};

struct CycloneTransport {
  static constexpr const char* kName = "cyclone";
  CycloneConfig dds;
  CycloneTransport() {
    dds.domain_id = domain_for_current_test();
    dds.partition = unique_partition();
  }
  std::unique_ptr<Bus> make(const BusConfig& cfg, BusHandler& h) {
    return std::make_unique<CycloneBus>(dds, cfg, h);
  }
};

template <class T>
class BusContract : public ::testing::Test {
 protected:
  T transport;
  const std::uint32_t engine = unique_engine_id();

  std::unique_ptr<Bus> guard(BusHandler& h) {
    return transport.make(with_test_timing(guard_bus_config(engine)), h);
  }
  std::unique_ptr<Bus> cell(BusHandler& h) {
    return transport.make(with_test_timing(cell_bus_config(engine)), h);
  }
};

struct TransportNames {
  template <class T>
  static std::string GetName(int) {
    return T::kName;
  }
};
using Transports = ::testing::Types<LoopbackTransport, CycloneTransport>;
TYPED_TEST_SUITE(BusContract, Transports, TransportNames);

// Both ends of `topic` see each other (discovery done) within 10 s.
bool matched(const Bus& writer, const Bus& reader, Topic topic) {
  return eventually(
      [&] { return writer.counters(topic).matched >= 1 && reader.counters(topic).matched >= 1; });
}
bool all_matched(const Bus& guard, const Bus& cell) {
  for (Topic t : {Topic::kRingFilm, Topic::kWearState, Topic::kSapphireRisk, Topic::kLoopStatistics,
                  Topic::kGuardStatus, Topic::kHeartbeat, Topic::kCommandAck}) {
    if (!matched(guard, cell, t)) return false;
  }
  return matched(cell, guard, Topic::kEngineState) && matched(cell, guard, Topic::kCommand);
}

// Every received sample equals the one sent with its sequence number; the last one arrived
// (keep last 1 may drop earlier ones, never change one).
template <class M, class Make>
void expect_received(const Recorder& rec, std::uint32_t engine, std::uint64_t last, Make make) {
  ASSERT_TRUE(rec.wait_until([&] {
    const auto v = rec.samples<M>();
    return !v.empty() && v.back().sequence_number == last;
  })) << "last sample of "
      << topic_name(TopicOf<M>::kTopic) << " never arrived";
  for (const M& m : rec.samples<M>()) {
    EXPECT_EQ(m, stamped(make(m.sequence_number), engine))
        << topic_name(TopicOf<M>::kTopic) << " #" << m.sequence_number;
  }
}

TYPED_TEST(BusContract, EveryTopicArrivesEqualToWhatWasSent) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);
  auto c = this->cell(at_cell);
  ASSERT_TRUE(all_matched(*g, *c));

  constexpr std::uint64_t kLast = 3;
  for (std::uint64_t s = 1; s <= kLast; ++s) {
    RingFilm f = ring_film(s);
    f.engine_id = 999'999;  // overwritten by the bus (stamping)
    f.version = 77;
    EXPECT_EQ(g->publish(f), PublishStatus::kOk);
    EXPECT_EQ(g->publish(wear_state(s)), PublishStatus::kOk);
    EXPECT_EQ(g->publish(sapphire_risk(s)), PublishStatus::kOk);
    EXPECT_EQ(g->publish(loop_statistics(s)), PublishStatus::kOk);
    EXPECT_EQ(g->publish(heartbeat(s)), PublishStatus::kOk);
    EXPECT_EQ(c->publish(engine_state(s)), PublishStatus::kOk);
    EXPECT_EQ(c->publish(command(5, static_cast<std::uint32_t>(s))), PublishStatus::kOk);
    EXPECT_EQ(g->publish(answer(command(6, static_cast<std::uint32_t>(s)))), PublishStatus::kOk);
  }
  for (std::size_t q = 0; q < kGuardQuantityCount; ++q) {
    EXPECT_EQ(g->publish(guard_status(static_cast<GuardQuantity>(q), 1)), PublishStatus::kOk);
  }
  ASSERT_TRUE(g->flush(5'000'000'000));
  ASSERT_TRUE(c->flush(5'000'000'000));

  const std::uint32_t e = this->engine;
  expect_received<RingFilm>(at_cell, e, kLast, ring_film);
  expect_received<WearState>(at_cell, e, kLast, wear_state);
  expect_received<SapphireRisk>(at_cell, e, kLast, sapphire_risk);
  expect_received<LoopStatistics>(at_cell, e, kLast, loop_statistics);
  expect_received<Heartbeat>(at_cell, e, kLast, heartbeat);
  expect_received<EngineState>(at_guard, e, kLast, engine_state);

  // Reliable topics: every sample, in order.
  ASSERT_TRUE(at_cell.wait_until([&] {
    return at_cell.count<GuardStatus>() == kGuardQuantityCount &&
           at_cell.count<CommandAck>() == kLast;
  }));
  ASSERT_TRUE(at_guard.wait_until([&] { return at_guard.count<Command>() == kLast; }));
  const auto status = at_cell.samples<GuardStatus>();
  for (std::size_t q = 0; q < kGuardQuantityCount; ++q) {
    EXPECT_EQ(status[q], stamped(guard_status(static_cast<GuardQuantity>(q), 1), e));
  }
  const auto commands = at_guard.samples<Command>();
  const auto acks = at_cell.samples<CommandAck>();
  for (std::uint32_t s = 1; s <= kLast; ++s) {
    EXPECT_EQ(commands[s - 1], stamped(command(5, s), e));
    EXPECT_EQ(acks[s - 1], stamped(answer(command(6, s)), e));
  }
  EXPECT_EQ(c->counters(Topic::kRingFilm).received, at_cell.count<RingFilm>());
  EXPECT_EQ(g->counters(Topic::kRingFilm).written, kLast);
}

TYPED_TEST(BusContract, LateJoinerGetsNewestGuardStatusOfAllKeys) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);
  for (std::uint32_t round = 1; round <= 3; ++round) {
    for (std::size_t q = 0; q < kGuardQuantityCount; ++q) {
      ASSERT_EQ(g->publish(guard_status(static_cast<GuardQuantity>(q), round)), PublishStatus::kOk);
    }
  }
  ASSERT_TRUE(g->flush(5'000'000'000));

  auto c = this->cell(at_cell);  // joins after every status was written
  ASSERT_TRUE(
      at_cell.wait_until([&] { return at_cell.count<GuardStatus>() >= kGuardQuantityCount; }));
  // Transient local, keep last 1 per key: exactly the newest round of each of the 15 keys.
  std::map<GuardQuantity, std::vector<GuardStatus>> by_key;
  for (const GuardStatus& s : at_cell.samples<GuardStatus>()) by_key[s.quantity].push_back(s);
  ASSERT_EQ(by_key.size(), kGuardQuantityCount);
  for (const auto& [q, v] : by_key) {
    ASSERT_EQ(v.size(), 1U) << guard_quantity_name(q) << ": older rounds were kept";
    EXPECT_EQ(v[0], stamped(guard_status(q, 3), this->engine)) << guard_quantity_name(q);
  }
}

TYPED_TEST(BusContract, SilentTopicReportsDeadlineMisses) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);
  auto c = this->cell(at_cell);
  ASSERT_TRUE(matched(*g, *c, Topic::kRingFilm));
  ASSERT_TRUE(matched(*c, *g, Topic::kEngineState));
  // No instance yet, so nothing can be late.
  EXPECT_EQ(c->counters(Topic::kRingFilm).deadline_missed, 0U);

  for (std::uint64_t s = 1; s <= 3; ++s) {
    ASSERT_EQ(g->publish(ring_film(s)), PublishStatus::kOk);
    ASSERT_EQ(c->publish(engine_state(s)), PublishStatus::kOk);
  }
  ASSERT_TRUE(at_cell.wait_until([&] { return at_cell.count<RingFilm>() >= 1; }));
  ASSERT_TRUE(at_guard.wait_until([&] { return at_guard.count<EngineState>() >= 1; }));
  // Then silence: a miss per deadline, reported on the receive thread (the handler).
  ASSERT_TRUE(at_cell.wait_until([&] {
    return at_cell.count_events(BusEventKind::kDeadlineMissed, Topic::kRingFilm) >= 2;
  })) << "no requested-deadline-missed on the ring film reader";
  EXPECT_GE(c->counters(Topic::kRingFilm).deadline_missed, 2U);
  ASSERT_TRUE(at_guard.wait_until([&] {
    return at_guard.count_events(BusEventKind::kDeadlineMissed, Topic::kEngineState) >= 1;
  })) << "no requested-deadline-missed on the guard's engine-state reader";
  // A topic that never carried data has no instance and misses nothing.
  EXPECT_EQ(c->counters(Topic::kWearState).deadline_missed, 0U);
}

TYPED_TEST(BusContract, SilentHeartbeatWriterLosesLiveliness) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);
  auto c = this->cell(at_cell);
  ASSERT_TRUE(matched(*g, *c, Topic::kHeartbeat));
  for (std::uint64_t s = 1; s <= 5; ++s) {
    ASSERT_EQ(g->publish(heartbeat(s)), PublishStatus::kOk);
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_TRUE(at_cell.wait_until([&] { return at_cell.count<Heartbeat>() >= 1; }));
  // The writer stops: one lease later it is not alive (manual by topic: only its writes
  // assert it; automatic liveliness would keep it alive).
  ASSERT_TRUE(at_cell.wait_until([&] {
    const auto k = c->counters(Topic::kHeartbeat);
    return k.alive_writers == 0 && k.not_alive_writers == 1;
  })) << "liveliness never lost";
  bool saw_zero = false;
  for (const BusEvent& e : at_cell.events()) {
    saw_zero |= e.kind == BusEventKind::kLivelinessChanged && e.topic == Topic::kHeartbeat &&
                e.alive == 0 && e.change == -1;
  }
  EXPECT_TRUE(saw_zero) << "no liveliness-changed event with alive count 0";
  // Its next heartbeat makes it alive again.
  ASSERT_EQ(g->publish(heartbeat(6)), PublishStatus::kOk);
  ASSERT_TRUE(at_cell.wait_until([&] {
    const auto k = c->counters(Topic::kHeartbeat);
    return k.alive_writers == 1 && k.not_alive_writers == 0;
  }));
  // A writer that leaves is gone from both counts.
  g.reset();
  ASSERT_TRUE(at_cell.wait_until([&] {
    const auto k = c->counters(Topic::kHeartbeat);
    return k.alive_writers == 0 && k.not_alive_writers == 0 && k.matched == 0;
  }));
}

TYPED_TEST(BusContract, EveryCommandIsAcknowledgedWithItsSequence) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);
  at_guard.answer_commands_with(g.get());  // answers from the receive thread
  auto c = this->cell(at_cell);
  ASSERT_TRUE(matched(*c, *g, Topic::kCommand));
  ASSERT_TRUE(matched(*g, *c, Topic::kCommandAck));

  constexpr std::uint32_t kSender = 42, kCount = 6;
  for (std::uint32_t s = 1; s <= kCount; ++s) {
    ASSERT_EQ(c->publish(command(kSender, s)), PublishStatus::kOk);
  }
  ASSERT_TRUE(at_cell.wait_until([&] { return at_cell.count<CommandAck>() == kCount; }));
  std::set<std::uint32_t> acked;
  for (const CommandAck& a : at_cell.samples<CommandAck>()) {
    EXPECT_EQ(a, stamped(answer(command(kSender, a.sequence_number)), this->engine));
    EXPECT_EQ(a.status, a.sequence_number % 2 == 1 ? AckStatus::kAccepted : AckStatus::kRefused);
    acked.insert(a.sequence_number);
  }
  EXPECT_EQ(acked, (std::set<std::uint32_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(at_guard.count<Command>(), kCount);
  EXPECT_EQ(g->counters(Topic::kCommand).auto_acked, 0U);
}

TYPED_TEST(BusContract, OtherEnginesAreFilteredUnlessAllEngines) {
  Recorder at_a, at_b, at_cell, at_fleet;
  const std::uint32_t other = this->engine + 1;
  auto a = this->guard(at_a);
  auto b = this->transport.make(with_test_timing(guard_bus_config(other)), at_b);
  auto c = this->cell(at_cell);
  BusConfig fleet_cfg = with_test_timing(cell_bus_config(this->engine));
  fleet_cfg.writes = {};
  fleet_cfg.all_engines = true;
  auto fleet = this->transport.make(fleet_cfg, at_fleet);
  ASSERT_TRUE(eventually([&] {
    return a->counters(Topic::kGuardStatus).matched >= 2 &&
           b->counters(Topic::kGuardStatus).matched >= 2;
  }));
  ASSERT_EQ(a->publish(guard_status(GuardQuantity::kWearRate, 1)), PublishStatus::kOk);
  ASSERT_EQ(b->publish(guard_status(GuardQuantity::kWearRate, 2)), PublishStatus::kOk);
  ASSERT_TRUE(at_fleet.wait_until([&] { return at_fleet.count<GuardStatus>() == 2; }));
  ASSERT_TRUE(eventually([&] {
    return c->counters(Topic::kGuardStatus).filtered == 1 && at_cell.count<GuardStatus>() == 1;
  }));
  EXPECT_EQ(at_cell.samples<GuardStatus>()[0].engine_id, this->engine);
  std::set<std::uint32_t> engines;
  for (const GuardStatus& s : at_fleet.samples<GuardStatus>()) engines.insert(s.engine_id);
  EXPECT_EQ(engines, (std::set<std::uint32_t>{this->engine, other}));
  EXPECT_EQ(fleet->publish(engine_state(1)), PublishStatus::kNotWriter);
}

TYPED_TEST(BusContract, IncompatibleQosDoesNotMatch) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);  // offers a 100 ms deadline and a 300 ms lease
  BusConfig strict = with_test_timing(cell_bus_config(this->engine));
  strict.telemetry_deadline_ns = kTestDeadlineNs / 2;  // requests more than is offered
  strict.heartbeat_lease_ns = kTestLeaseNs / 3;
  auto c = this->transport.make(strict, at_cell);
  ASSERT_TRUE(matched(*g, *c, Topic::kGuardStatus));  // the other classes still match
  ASSERT_TRUE(eventually([&] {
    return c->counters(Topic::kRingFilm).incompatible_qos >= 1 &&
           g->counters(Topic::kRingFilm).incompatible_qos >= 1 &&
           c->counters(Topic::kHeartbeat).incompatible_qos >= 1;
  }));
  EXPECT_EQ(c->counters(Topic::kRingFilm).matched, 0);
  EXPECT_EQ(c->counters(Topic::kHeartbeat).matched, 0);
  ASSERT_EQ(g->publish(ring_film(1)), PublishStatus::kOk);
  ASSERT_EQ(g->publish(guard_status(GuardQuantity::kFilmRatio, 1)), PublishStatus::kOk);
  ASSERT_TRUE(at_cell.wait_until([&] { return at_cell.count<GuardStatus>() == 1; }));
  ASSERT_TRUE(g->flush(5'000'000'000));
  EXPECT_EQ(at_cell.count<RingFilm>(), 0U);
}

TYPED_TEST(BusContract, PublishRefusesWhatItMust) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);
  auto c = this->cell(at_cell);
  EXPECT_EQ(c->publish(ring_film(1)), PublishStatus::kNotWriter);
  EXPECT_EQ(g->publish(engine_state(1)), PublishStatus::kNotWriter);
  EXPECT_EQ(g->publish(command(1, 1)), PublishStatus::kNotWriter);

  RingFilm f = ring_film(1);
  f.node_count = 0;
  EXPECT_EQ(g->publish(f), PublishStatus::kInvalid);
  f.node_count = static_cast<std::uint16_t>(kRingNodes + 1);
  EXPECT_EQ(g->publish(f), PublishStatus::kInvalid);
  GuardStatus s = guard_status(GuardQuantity::kLoopHealth, 1);
  s.quantity = static_cast<GuardQuantity>(kGuardQuantityCount);  // outside the fixed key set
  EXPECT_EQ(g->publish(s), PublishStatus::kInvalid);
  CommandAck a = answer(command(1, 1));
  a.reason = AckReason::kCausePersists;  // accepted with a refusal reason
  EXPECT_EQ(g->publish(a), PublishStatus::kInvalid);
  Command cmd = command(1, 1);
  cmd.code = CommandCode::kNone;
  EXPECT_EQ(c->publish(cmd), PublishStatus::kInvalid);
  cmd = command(0, 1);  // no sender
  EXPECT_EQ(c->publish(cmd), PublishStatus::kInvalid);

  EXPECT_EQ(g->counters(Topic::kRingFilm).refused_invalid, 2U);
  EXPECT_EQ(g->counters(Topic::kRingFilm).queued, 0U);
  EXPECT_EQ(g->counters(Topic::kGuardStatus).refused_invalid, 1U);
  EXPECT_EQ(c->counters(Topic::kCommand).refused_invalid, 2U);
}

TYPED_TEST(BusContract, PublishDoesNotAllocate) {
  Recorder at_guard, at_cell;
  auto g = this->guard(at_guard);
  auto c = this->cell(at_cell);
  const RingFilm f = ring_film(1);
  const GuardStatus s = guard_status(GuardQuantity::kStressRatio, 1);
  const Heartbeat h = heartbeat(1);
  const CommandAck a = answer(command(3, 1));
  const EngineState e = engine_state(1);
  const Command cmd = command(3, 1);
  std::size_t ok = 0;
  {
    ringguard::test::NoAllocationScope guard_scope("publish, 200 rounds of every topic");
    for (int i = 0; i < 200; ++i) {  // more than the queues hold: kQueueFull is tried too
      ok += g->publish(f) == PublishStatus::kOk;
      ok += g->publish(s) == PublishStatus::kOk;
      ok += g->publish(h) == PublishStatus::kOk;
      ok += g->publish(a) == PublishStatus::kOk;
      ok += c->publish(e) == PublishStatus::kOk;
      ok += c->publish(cmd) == PublishStatus::kOk;
    }
  }
  EXPECT_GT(ok, 0U);
  ASSERT_TRUE(g->flush(5'000'000'000));
  const auto k = g->counters(Topic::kRingFilm);
  EXPECT_EQ(k.queued + k.dropped_full, 200U);
}

}  // namespace
