// The Cyclone DDS transport (issue 8) beyond the shared contract: the QoS read back from
// every entity, the registered GuardStatus key set, setup errors, the shipped loopback
// configuration, the bus's own answers to malformed commands (written with the raw C API),
// and real participants in two processes over UDP on lo (tests/helpers/dds_peer.cpp is the
// other process): a late joiner across processes, every topic both ways, deadline and
// liveliness loss, commands and their acks.
//
// Domain ids: kDomains, one per test (ctest runs the tests in parallel), well away from 0;
// a partition unique to this process keeps other test runs on the host out.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "dds_support.hpp"
#include "idl/ringguard.h"  // the idlc output: the raw C writer of MalformedCommands...
#include "ringguard/bus/dds_cyclone.hpp"

namespace {

using namespace ringguard::test::dds;  // NOLINT(google-build-using-namespace)
using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr std::pair<const char*, std::uint32_t> kDomains[] = {
    {"QosIsExplicitOnEveryEntity", 170},
    {"GuardStatusKeySetIsRegisteredAtStart", 171},
    {"SetupErrorsNameTheCause", 172},
    {"MalformedCommandsAreRefusedByTheBus", 173},
    {"LateJoinerInAnotherProcessGetsCurrentGuardStatus", 174},
    {"TelemetryDeadlineAndLivelinessAcrossProcesses", 175},
    {"CommandsToAGuardInAnotherProcessAreAcknowledged", 176},
    {"GuardReceivesInputsAndCommandsFromAnotherProcess", 177},
};

CycloneConfig config_for_current_test() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  CycloneConfig c;
  c.partition = unique_partition();
  c.domain_id = 199;
  for (const auto& [test, id] : kDomains) {
    if (name == test) c.domain_id = id;
  }
  EXPECT_NE(c.domain_id, 199U) << "test " << name << " has no domain id in kDomains";
  return c;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- the configuration -------------------------------------------------------------------

TEST(DdsCyclone, LoopbackConfigIsTheShippedFileAndLoopbackOnly) {
  const std::string file =
      read_file(std::string(RINGGUARD_SOURCE_DIR) + "/bus/config/cyclonedds-loopback.xml");
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(loopback_config_xml(), file);
  const std::string& x = loopback_config_xml();
  EXPECT_NE(x.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(x.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(x.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(x.find("<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"), std::string::npos);
  // Every address in it is the loopback one.
  const std::regex address("address=\"([^\"]*)\"");
  int peers = 0;
  for (auto it = std::sregex_iterator(x.begin(), x.end(), address); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ((*it)[1].str(), "127.0.0.1");
    ++peers;
  }
  EXPECT_EQ(peers, 1);
}

// ---- QoS ---------------------------------------------------------------------------------

struct QosView {
  explicit QosView(dds_entity_t e) : q(dds_create_qos()) { ok = dds_get_qos(e, q) == 0; }
  ~QosView() { dds_delete_qos(q); }
  QosView(const QosView&) = delete;
  QosView& operator=(const QosView&) = delete;
  dds_qos_t* q;
  bool ok{false};
};

void expect_class_qos(dds_entity_t e, Topic t, bool writer) {
  SCOPED_TRACE(std::string(topic_name(t)) + (writer ? " writer" : " reader"));
  QosView v(e);
  ASSERT_TRUE(v.ok);
  dds_reliability_kind_t rel{};
  dds_duration_t blocking = 0;
  dds_history_kind_t hist{};
  int32_t depth = 0;
  dds_durability_kind_t dur{};
  dds_duration_t deadline = 0;
  dds_liveliness_kind_t live{};
  dds_duration_t lease = 0;
  ASSERT_TRUE(dds_qget_reliability(v.q, &rel, &blocking));
  ASSERT_TRUE(dds_qget_history(v.q, &hist, &depth));
  ASSERT_TRUE(dds_qget_durability(v.q, &dur));
  ASSERT_TRUE(dds_qget_deadline(v.q, &deadline));
  ASSERT_TRUE(dds_qget_liveliness(v.q, &live, &lease));
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
  switch (traffic_class(t)) {
    case TrafficClass::kTelemetry:
      EXPECT_EQ(rel, DDS_RELIABILITY_BEST_EFFORT);
      EXPECT_EQ(depth, 1);
      EXPECT_EQ(dur, DDS_DURABILITY_VOLATILE);
      EXPECT_EQ(deadline, kTestDeadlineNs);
      EXPECT_EQ(live, DDS_LIVELINESS_AUTOMATIC);
      break;
    case TrafficClass::kStatus: {
      EXPECT_EQ(rel, DDS_RELIABILITY_RELIABLE);
      EXPECT_EQ(depth, 1);
      EXPECT_EQ(dur, DDS_DURABILITY_TRANSIENT_LOCAL);
      EXPECT_EQ(deadline, DDS_INFINITY);
      dds_duration_t cleanup = 0;
      dds_history_kind_t ds_hist{};
      int32_t ds_depth = 0, ms = 0, mi = 0, mspi = 0;
      ASSERT_TRUE(dds_qget_durability_service(v.q, &cleanup, &ds_hist, &ds_depth, &ms, &mi, &mspi));
      EXPECT_EQ(ds_hist, DDS_HISTORY_KEEP_LAST);
      EXPECT_EQ(ds_depth, 1);
      break;
    }
    case TrafficClass::kHeartbeat:
      EXPECT_EQ(rel, DDS_RELIABILITY_RELIABLE);
      EXPECT_EQ(depth, 1);
      EXPECT_EQ(live, DDS_LIVELINESS_MANUAL_BY_TOPIC);
      EXPECT_EQ(lease, kTestLeaseNs);
      break;
    case TrafficClass::kCommand:
      EXPECT_EQ(rel, DDS_RELIABILITY_RELIABLE);
      EXPECT_EQ(depth, 16);
      EXPECT_EQ(dur, DDS_DURABILITY_VOLATILE);
      break;
  }
  if (writer) {
    bool autodispose = true;
    ASSERT_TRUE(dds_qget_writer_data_lifecycle(v.q, &autodispose));
    EXPECT_FALSE(autodispose) << "instances must never be disposed during a run";
  }
}

TEST(DdsCyclone, QosIsExplicitOnEveryEntity) {
  const CycloneConfig dds = config_for_current_test();
  Recorder hg, hc;
  CycloneBus guard(dds, with_test_timing(guard_bus_config(unique_engine_id())), hg);
  CycloneBus cell(dds, with_test_timing(cell_bus_config(guard.config().engine_id)), hc);
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    const auto t = static_cast<Topic>(i);
    const bool guard_writes = kGuardWrites.contains(t);
    CycloneBus& w = guard_writes ? guard : cell;
    CycloneBus& r = guard_writes ? cell : guard;
    ASSERT_GT(w.writer(t), 0) << topic_name(t);
    ASSERT_GT(r.reader(t), 0) << topic_name(t);
    EXPECT_EQ(w.reader(t), 0) << topic_name(t);
    EXPECT_EQ(r.writer(t), 0) << topic_name(t);
    expect_class_qos(w.writer(t), t, true);
    expect_class_qos(r.reader(t), t, false);
  }
  // The participant of each bus is its own, on the configured domain.
  EXPECT_NE(guard.participant(), cell.participant());
  dds_domainid_t id = 0;
  ASSERT_EQ(dds_get_domainid(guard.participant(), &id), 0);
  EXPECT_EQ(id, dds.domain_id);
}

TEST(DdsCyclone, GuardStatusKeySetIsRegisteredAtStart) {
  const CycloneConfig dds = config_for_current_test();
  Recorder h;
  const std::uint32_t engine = unique_engine_id();
  CycloneBus guard(dds, with_test_timing(guard_bus_config(engine)), h);
  const dds_entity_t wr = guard.writer(Topic::kGuardStatus);
  for (int q = 0; q < 15; ++q) {
    ringguard_GuardStatus key{};
    key.engine_id = engine;
    key.quantity = static_cast<ringguard_GuardQuantity>(q);
    EXPECT_NE(dds_lookup_instance(wr, &key), DDS_HANDLE_NIL) << "quantity " << q;
  }
  ringguard_GuardStatus other{};
  other.engine_id = engine + 1;
  EXPECT_EQ(dds_lookup_instance(wr, &other), DDS_HANDLE_NIL);
}

TEST(DdsCyclone, SetupErrorsNameTheCause) {
  CycloneConfig dds = config_for_current_test();
  Recorder h;
  const BusConfig cfg = guard_bus_config(1);
  CycloneConfig bad = dds;
  bad.domain_id = kMaxDomainId + 1;
  EXPECT_THROW({ CycloneBus b(bad, cfg, h); }, std::invalid_argument);
  bad = dds;
  bad.partition = "ring*";
  EXPECT_THROW({ CycloneBus b(bad, cfg, h); }, std::invalid_argument);
  bad = dds;
  bad.xml = "<CycloneDDS><Domain id=\"any\"><NoSuchElement/></Domain></CycloneDDS>";
  try {
    CycloneBus b(bad, cfg, h);
    ADD_FAILURE() << "a bad configuration was accepted";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("dds_create_domain"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(dds.domain_id)), std::string::npos);
    EXPECT_LT(e.retcode(), 0);
  }
  // One domain object per id in a process: a second configuration for it is refused.
  CycloneBus first(dds, cfg, h);
  bad = dds;
  bad.xml = loopback_config_xml() + " ";
  EXPECT_THROW({ CycloneBus b(bad, cfg, h); }, DdsError);
  CycloneBus second(dds, cell_bus_config(1), h);  // the same configuration shares it
  EXPECT_NE(first.participant(), second.participant());
}

// Commands a guard refuses by itself: written by a raw C writer (our own bus stamps the
// version and refuses COMMAND_NONE, so only a foreign sender can send them).
TEST(DdsCyclone, MalformedCommandsAreRefusedByTheBus) {
  const CycloneConfig dds = config_for_current_test();
  Recorder at_guard, at_cell;
  const std::uint32_t engine = unique_engine_id();
  CycloneBus guard(dds, with_test_timing(guard_bus_config(engine)), at_guard);
  BusConfig acks_only = with_test_timing(cell_bus_config(engine));
  acks_only.writes = {};
  acks_only.reads = {Topic::kCommandAck};
  CycloneBus cell(dds, acks_only, at_cell);

  // The foreign sender: its own participant on the same (in-process) domain.
  const dds_entity_t pp = dds_create_participant(dds.domain_id, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, dds.partition.c_str());
  const dds_entity_t pub = dds_create_publisher(pp, q, nullptr);
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 16);
  const dds_entity_t topic =
      dds_create_topic(pp, &ringguard_Command_desc, topic_name(Topic::kCommand), q, nullptr);
  const dds_entity_t wr = dds_create_writer(pub, topic, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(wr, 0);
  ASSERT_TRUE(eventually([&] {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(wr, &s) == 0 && s.current_count >= 1 &&
           guard.counters(Topic::kCommand).matched >= 1 &&
           cell.counters(Topic::kCommandAck).matched >= 1;
  }));
  ringguard_Command c{};
  c.engine_id = engine;
  c.version = ringguard_COMMAND_VERSION + 1;  // from a newer sender
  c.sender_id = 9;
  c.sequence_number = 1;
  c.code = ringguard_COMMAND_RESET_GUARD;
  ASSERT_EQ(dds_write(wr, &c), 0);
  c.version = ringguard_COMMAND_VERSION;
  c.sequence_number = 2;
  c.code = ringguard_COMMAND_NONE;
  ASSERT_EQ(dds_write(wr, &c), 0);
  c.sequence_number = 3;  // a good one: goes to the handler, which does not answer here
  c.code = ringguard_COMMAND_RESET_GUARD;
  ASSERT_EQ(dds_write(wr, &c), 0);

  ASSERT_TRUE(at_cell.wait_until([&] { return at_cell.count<CommandAck>() == 2; }));
  std::map<std::uint32_t, CommandAck> acks;
  for (const CommandAck& a : at_cell.samples<CommandAck>()) acks[a.sequence_number] = a;
  ASSERT_EQ(acks.count(1), 1U);
  ASSERT_EQ(acks.count(2), 1U);
  EXPECT_EQ(acks[1].status, AckStatus::kRefused);
  EXPECT_EQ(acks[1].reason, AckReason::kUnsupportedVersion);
  EXPECT_EQ(acks[2].status, AckStatus::kRefused);
  EXPECT_EQ(acks[2].reason, AckReason::kUnknownCode);
  EXPECT_EQ(acks[1].sender_id, 9U);
  EXPECT_EQ(acks[1].engine_id, engine);
  ASSERT_TRUE(at_guard.wait_until([&] { return at_guard.count<Command>() == 1; }));
  EXPECT_EQ(at_guard.samples<Command>()[0].sequence_number, 3U);
  EXPECT_EQ(guard.counters(Topic::kCommand).auto_acked, 2U);
  EXPECT_EQ(dds_delete(pp), 0);
}

// ---- two processes -------------------------------------------------------------------

std::vector<std::string> peer_args(const char* mode, const CycloneConfig& dds,
                                   std::uint32_t engine) {
  return {RINGGUARD_DDS_PEER, mode, std::to_string(dds.domain_id), dds.partition,
          std::to_string(engine)};
}

void expect_clean_exit(ChildProcess& peer) {
  peer.write_line("exit");
  const auto st = peer.wait_exit(seconds(10));
  ASSERT_TRUE(st.has_value()) << "the peer did not exit";
  EXPECT_TRUE(WIFEXITED(*st) && WEXITSTATUS(*st) == 0) << "peer status " << *st;
}

TEST(DdsCyclone, LateJoinerInAnotherProcessGetsCurrentGuardStatus) {
  const CycloneConfig dds = config_for_current_test();
  const std::uint32_t engine = unique_engine_id();
  ChildProcess peer(peer_args("guard", dds, engine));
  ASSERT_TRUE(peer.expect_line("READY", seconds(10))) << "the peer guard never got ready";

  Recorder at_cell;  // joins after all three rounds were written by the other process
  CycloneBus cell(dds, with_test_timing(cell_bus_config(engine)), at_cell);
  ASSERT_TRUE(
      at_cell.wait_until([&] { return at_cell.count<GuardStatus>() >= kGuardQuantityCount; }));
  std::map<GuardQuantity, std::vector<GuardStatus>> by_key;
  for (const GuardStatus& s : at_cell.samples<GuardStatus>()) by_key[s.quantity].push_back(s);
  ASSERT_EQ(by_key.size(), kGuardQuantityCount);
  for (const auto& [q, v] : by_key) {
    ASSERT_EQ(v.size(), 1U) << guard_quantity_name(q);
    EXPECT_EQ(v[0], stamped(guard_status(q, 3), engine)) << guard_quantity_name(q);
  }
  expect_clean_exit(peer);
}

TEST(DdsCyclone, TelemetryDeadlineAndLivelinessAcrossProcesses) {
  const CycloneConfig dds = config_for_current_test();
  const std::uint32_t engine = unique_engine_id();
  Recorder at_cell;
  CycloneBus cell(dds, with_test_timing(cell_bus_config(engine)), at_cell);
  ChildProcess peer(peer_args("guard", dds, engine));
  ASSERT_TRUE(peer.expect_line("READY", seconds(10)));

  // Every guard output arrives, equal to the sample of its sequence number.
  ASSERT_TRUE(at_cell.wait_until([&] {
    return at_cell.count<RingFilm>() >= 3 && at_cell.count<WearState>() >= 3 &&
           at_cell.count<SapphireRisk>() >= 3 && at_cell.count<LoopStatistics>() >= 3 &&
           at_cell.count<Heartbeat>() >= 3 && at_cell.count<GuardStatus>() >= 15;
  }));
  for (const RingFilm& m : at_cell.samples<RingFilm>()) {
    EXPECT_EQ(m, stamped(ring_film(m.sequence_number), engine));
  }
  for (const WearState& m : at_cell.samples<WearState>()) {
    EXPECT_EQ(m, stamped(wear_state(m.sequence_number), engine));
  }
  for (const SapphireRisk& m : at_cell.samples<SapphireRisk>()) {
    EXPECT_EQ(m, stamped(sapphire_risk(m.sequence_number), engine));
  }
  for (const LoopStatistics& m : at_cell.samples<LoopStatistics>()) {
    EXPECT_EQ(m, stamped(loop_statistics(m.sequence_number), engine));
  }
  for (const Heartbeat& m : at_cell.samples<Heartbeat>()) {
    EXPECT_EQ(m, stamped(heartbeat(m.sequence_number), engine));
  }
  ASSERT_TRUE(eventually([&] { return cell.counters(Topic::kHeartbeat).alive_writers == 1; }));

  // The other process stops writing (it stays up): deadline misses, then liveliness lost.
  peer.write_line("quiet");
  ASSERT_TRUE(peer.expect_line("QUIET", seconds(10)));
  ASSERT_TRUE(at_cell.wait_until([&] {
    return at_cell.count_events(BusEventKind::kDeadlineMissed, Topic::kRingFilm) >= 1;
  })) << "no requested-deadline-missed across processes";
  ASSERT_TRUE(at_cell.wait_until([&] {
    const auto k = cell.counters(Topic::kHeartbeat);
    return k.alive_writers == 0 && k.not_alive_writers == 1;
  })) << "liveliness not lost across processes";
  EXPECT_EQ(cell.counters(Topic::kHeartbeat).matched, 1);  // the writer is still there
  expect_clean_exit(peer);
}

TEST(DdsCyclone, CommandsToAGuardInAnotherProcessAreAcknowledged) {
  const CycloneConfig dds = config_for_current_test();
  const std::uint32_t engine = unique_engine_id();
  ChildProcess peer(peer_args("guard", dds, engine));
  ASSERT_TRUE(peer.expect_line("READY", seconds(10)));
  Recorder at_cell;
  CycloneBus cell(dds, with_test_timing(cell_bus_config(engine)), at_cell);

  // Send 1 … 5, again every 300 ms while unacknowledged (reliable delivery starts only once
  // both ends have discovered each other; the operator console repeats just the same).
  constexpr std::uint32_t kSender = 31, kCount = 5;
  std::map<std::uint32_t, CommandAck> first;
  const auto until = std::chrono::steady_clock::now() + seconds(15);
  while (first.size() < kCount && std::chrono::steady_clock::now() < until) {
    for (std::uint32_t s = 1; s <= kCount; ++s) {
      if (first.count(s) == 0) {
        ASSERT_EQ(cell.publish(command(kSender, s)), PublishStatus::kOk);
      }
    }
    (void)at_cell.wait_until(
        [&] {
          for (const CommandAck& a : at_cell.samples<CommandAck>()) {
            first.emplace(a.sequence_number, a);
          }
          return first.size() == kCount;
        },
        milliseconds(300));
  }
  ASSERT_EQ(first.size(), kCount) << "acks missing";
  for (const auto& [s, a] : first) {
    EXPECT_EQ(a, stamped(answer(command(kSender, s)), engine)) << "sequence " << s;
  }
  expect_clean_exit(peer);
}

TEST(DdsCyclone, GuardReceivesInputsAndCommandsFromAnotherProcess) {
  const CycloneConfig dds = config_for_current_test();
  const std::uint32_t engine = unique_engine_id();
  Recorder at_guard;
  CycloneBus guard(dds, with_test_timing(guard_bus_config(engine)), at_guard);
  at_guard.answer_commands_with(&guard);
  ChildProcess peer(peer_args("cell", dds, engine));

  std::vector<std::string> lines;
  ASSERT_TRUE(peer.expect_line("ACKED", seconds(20), &lines))
      << "the peer cell got no acks; it said: " << (lines.empty() ? "" : lines.back());
  std::set<std::string> acks(lines.begin(), lines.end());
  EXPECT_EQ(acks.count("ACK 1 0 0"), 1U);  // accepted, no reason
  EXPECT_EQ(acks.count("ACK 2 1 1"), 1U);  // refused, cause persists
  EXPECT_EQ(acks.count("ACK 3 0 0"), 1U);
  EXPECT_EQ(acks.count("ACK 4 1 1"), 1U);

  ASSERT_TRUE(at_guard.wait_until([&] { return at_guard.count<EngineState>() >= 3; }));
  for (const EngineState& m : at_guard.samples<EngineState>()) {
    EXPECT_EQ(m, stamped(engine_state(m.sequence_number), engine));
  }
  std::set<std::uint32_t> seen;
  for (const Command& c : at_guard.samples<Command>()) {
    EXPECT_EQ(c, stamped(command(77, c.sequence_number), engine));
    seen.insert(c.sequence_number);
  }
  EXPECT_EQ(seen, (std::set<std::uint32_t>{1, 2, 3, 4}));
  expect_clean_exit(peer);
  // The peer's writers left: the guard's engine-state reader sees no writer any more.
  EXPECT_TRUE(eventually([&] { return guard.counters(Topic::kEngineState).matched == 0; }));
}

}  // namespace
