// ringguardd over DDS on loopback (issues 8/9): the real daemon binary, its inputs from a
// test-cell DDS participant in this process (engine state at 1 kHz, an operator command), its
// outputs read back through the bus's own Cyclone transport. Domain 190 (the bus tests use
// 150–177), an engine id and partition of this process's own.
//
// Checks (also `ringguard monitor --once` as a late-joining process): ring film samples of the
// engine's 31 nodes with a stepped estimate once the engine state flows; the 15 guard-status keys,
// the crank-angle input OK while fed; a late-joining reader gets all 15 keys at once (transient
// local); heartbeat and loop statistics; the reset command acknowledged with its sequence number;
// the crank-angle input ALARM once the engine state stops (its channel goes stale); the daemon
// exits 0 at the end of --duration.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <thread>

#include "dds_support.hpp"
#include "ringguard/bus/dds_cyclone.hpp"

namespace {
namespace dds = ringguard::bus::dds;
namespace t = ringguard::test::dds;
using std::chrono::milliseconds;

constexpr std::uint32_t kDomain = 190;

std::string run_dir() {
  const std::string d = std::string(RINGGUARD_BINARY_DIR) + "/test_daemon_dds";
  std::filesystem::create_directories(d);
  return d;
}

TEST(DaemonDds, InputsInOutputsOutAcksAndFailSafeOnLoss) {
  const std::string src = RINGGUARD_SOURCE_DIR;
  const std::string cfg = src + "/tests/data/change_indication/engine.toml";
  const std::string art = run_dir() + "/engine.h5";
  const std::string make = std::string(RINGGUARD_BINARY_DIR) + "/tools/ringguard tables -c " + cfg +
                           " -o " + art + " --grid 24,9,6,4 -q";
  ASSERT_EQ(std::system(make.c_str()), 0) << make;

  const std::uint32_t engine = t::unique_engine_id();
  const std::string partition = t::unique_partition();
  dds::CycloneConfig cc;
  cc.domain_id = kDomain;
  cc.partition = partition;
  t::Recorder cell_rx;
  dds::CycloneBus cell(cc, dds::cell_bus_config(engine), cell_rx);

  t::ChildProcess daemon({std::string(RINGGUARD_BINARY_DIR) + "/tools/ringguardd", "-c", cfg, "-a",
                          art, "--no-state", "--no-record", "-q", "--dds-domain",
                          std::to_string(kDomain), "--engine-id", std::to_string(engine),
                          "--dds-partition", partition, "--duration", "6"});

  // The test cell: engine state at 1 kHz for 3 s, 1500 rpm.
  std::atomic<bool> feeding{true};
  std::thread feeder([&] {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; feeding; ++k) {
      const double s = static_cast<double>(k) * 1e-3;
      dds::EngineState e;
      e.sequence_number = k + 1;
      e.time_ns = static_cast<std::int64_t>(k) * 1'000'000;
      e.crank_angle_deg = std::fmod(6.0 * 1500.0 * s + 30.0, 720.0);
      e.speed_rpm = 1500.0;
      e.oil_temperature_K = 353.15;
      e.coolant_temperature_K = 343.15;
      (void)cell.publish(e);
      std::this_thread::sleep_until(t0 + milliseconds(k + 1));
      if (s >= 3.0) break;
    }
  });

  // Ring film with a stepped estimate of 31 nodes.
  EXPECT_TRUE(cell_rx.wait_until(
      [&] {
        for (const auto& f : cell_rx.samples<dds::RingFilm>()) {
          if (f.node_count == 31 && f.estimate_status == 0 && f.h_min_m[0] > 0.0) return true;
        }
        return false;
      },
      std::chrono::seconds(15)))
      << "ring film samples: " << cell_rx.count<dds::RingFilm>();
  // The crank-angle input OK while fed.
  const auto crank_level = [&](dds::GuardLevel want) {
    for (const auto& g : cell_rx.samples<dds::GuardStatus>()) {
      if (g.quantity == dds::GuardQuantity::kInputCrankAngle && g.level == want) return true;
    }
    return false;
  };
  EXPECT_TRUE(cell_rx.wait_until([&] { return crank_level(dds::GuardLevel::kOk); }));

  // A late joiner gets every key at once.
  t::Recorder late_rx;
  dds::CycloneBus late(cc, dds::cell_bus_config(engine), late_rx);
  EXPECT_TRUE(late_rx.wait_until([&] {
    std::set<int> keys;
    for (const auto& g : late_rx.samples<dds::GuardStatus>())
      keys.insert(static_cast<int>(g.quantity));
    return keys.size() == 15;
  }));

  // `ringguard monitor --once`, a late-joining process of its own, shows the live state.
  {
    t::ChildProcess mon({std::string(RINGGUARD_BINARY_DIR) + "/tools/ringguard", "monitor",
                         "--once", "--dds-domain", std::to_string(kDomain), "--engine-id",
                         std::to_string(engine), "--dds-partition", partition, "--timeout", "15"});
    std::string view;
    while (const auto line = mon.read_line(std::chrono::seconds(20))) view += *line + "\n";
    const auto st = mon.wait_exit(std::chrono::seconds(10));
    ASSERT_TRUE(st.has_value());
    EXPECT_TRUE(WIFEXITED(*st) && WEXITSTATUS(*st) == 0) << view;
    EXPECT_NE(view.find("engine " + std::to_string(engine)), std::string::npos) << view;
    EXPECT_NE(view.find("input.crank_angle"), std::string::npos) << view;
    EXPECT_EQ(view.find("(not received)"), std::string::npos) << view;  // all 15 keys
    EXPECT_NE(view.find("heartbeat alive"), std::string::npos) << view;
    EXPECT_NE(view.find("min h/σ"), std::string::npos) << view;
    EXPECT_NE(view.find("(31 nodes)"), std::string::npos) << view;
  }

  // A reset command is acknowledged with its sequence number.
  dds::Command cmd;
  cmd.sender_id = 7;
  cmd.sequence_number = 1;
  cmd.code = dds::CommandCode::kResetGuard;
  ASSERT_EQ(cell.publish(cmd), dds::PublishStatus::kOk);
  EXPECT_TRUE(cell_rx.wait_until([&] {
    for (const auto& a : cell_rx.samples<dds::CommandAck>()) {
      if (a.sender_id == 7 && a.sequence_number == 1) return true;
    }
    return false;
  })) << "acks: "
      << cell_rx.count<dds::CommandAck>();
  EXPECT_TRUE(cell_rx.wait_until([&] { return cell_rx.count<dds::Heartbeat>() >= 3; }));
  EXPECT_TRUE(cell_rx.wait_until([&] { return cell_rx.count<dds::LoopStatistics>() >= 1; }));

  // The engine state stops: the crank-angle input goes stale and fails safe.
  feeding = false;
  feeder.join();
  EXPECT_TRUE(cell_rx.wait_until([&] { return crank_level(dds::GuardLevel::kAlarm); }));

  const auto status = daemon.wait_exit(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
}

}  // namespace
