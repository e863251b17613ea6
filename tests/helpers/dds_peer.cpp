// ringguard_dds_peer: the other process of the cross-process DDS tests
// (tests/unit/test_dds_cyclone.cpp). One CycloneBus on the loopback configuration.
//
//   ringguard_dds_peer guard <domain> <partition> <engine_id>
//     Publishes GuardStatus rounds 1, 2, 3 of all 15 quantities (tests/helpers/dds_support),
//     flushes, prints READY; then every 10 ms RingFilm, WearState, SapphireRisk,
//     LoopStatistics and a Heartbeat with sequence numbers 1, 2, …; answers every command by
//     answer() (odd accepted, even refused). Stdin "quiet": stops telemetry and heartbeats,
//     prints QUIET. Stdin "exit" or EOF: exits 0.
//   ringguard_dds_peer cell <domain> <partition> <engine_id>
//     Publishes EngineState 1, 2, … every 10 ms; sends commands 1 … 4 from sender 77, again
//     every 300 ms until each is acknowledged; prints "ACK <seq> <status> <reason>" per first
//     ack in sequence order, then ACKED (or ACK_TIMEOUT after 20 s). Exits 0 at "exit"/EOF.
// Exit 2 on bad arguments, 3 when the bus cannot be made.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "dds_support.hpp"
#include "ringguard/bus/dds_cyclone.hpp"

namespace {

using namespace ringguard::test::dds;  // NOLINT(google-build-using-namespace)

std::mutex g_out;
void say(const std::string& line) {
  std::lock_guard<std::mutex> lock(g_out);
  std::fputs((line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

int run_guard(const CycloneConfig& dds, std::uint32_t engine) {
  Recorder rec;
  CycloneBus bus(dds, with_test_timing(guard_bus_config(engine)), rec);
  rec.answer_commands_with(&bus);
  for (std::uint32_t round = 1; round <= 3; ++round) {
    for (std::size_t q = 0; q < kGuardQuantityCount; ++q) {
      (void)bus.publish(guard_status(static_cast<GuardQuantity>(q), round));
    }
  }
  if (!bus.flush(5'000'000'000)) return 4;
  say("READY");
  std::atomic<bool> quiet{false}, done{false};
  std::thread telemetry([&] {
    for (std::uint64_t seq = 1; !done.load(); ++seq) {
      if (!quiet.load()) {
        (void)bus.publish(ring_film(seq));
        (void)bus.publish(wear_state(seq));
        (void)bus.publish(sapphire_risk(seq));
        (void)bus.publish(loop_statistics(seq));
        (void)bus.publish(heartbeat(seq));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  std::string line;
  while (std::getline(std::cin, line) && line != "exit") {
    if (line == "quiet") {
      quiet.store(true);
      (void)bus.flush(1'000'000'000);
      say("QUIET");
    }
  }
  done.store(true);
  telemetry.join();
  return 0;
}

int run_cell(const CycloneConfig& dds, std::uint32_t engine) {
  Recorder rec;
  CycloneBus bus(dds, with_test_timing(cell_bus_config(engine)), rec);
  std::atomic<bool> done{false};
  std::thread inputs([&] {
    for (std::uint64_t seq = 1; !done.load(); ++seq) {
      (void)bus.publish(engine_state(seq));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  std::thread commands([&] {
    constexpr std::uint32_t kSender = 77, kCount = 4;
    std::map<std::uint32_t, CommandAck> first;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (first.size() < kCount && std::chrono::steady_clock::now() < until && !done.load()) {
      for (std::uint32_t s = 1; s <= kCount; ++s) {
        if (first.count(s) == 0) (void)bus.publish(command(kSender, s));
      }
      (void)rec.wait_until(
          [&] {
            for (const CommandAck& a : rec.samples<CommandAck>()) {
              if (a.sender_id == kSender) first.emplace(a.sequence_number, a);
            }
            return first.size() == kCount;
          },
          std::chrono::milliseconds(300));
    }
    if (first.size() < kCount) {
      say("ACK_TIMEOUT");
      return;
    }
    for (const auto& [s, a] : first) {
      say("ACK " + std::to_string(s) + " " + std::to_string(static_cast<int>(a.status)) + " " +
          std::to_string(static_cast<int>(a.reason)));
    }
    say("ACKED");
  });
  std::string line;
  while (std::getline(std::cin, line) && line != "exit") {
  }
  done.store(true);
  commands.join();
  inputs.join();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s guard|cell <domain> <partition> <engine_id>\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  ringguard::bus::dds::CycloneConfig dds;
  dds.domain_id = static_cast<std::uint32_t>(std::strtoul(argv[2], nullptr, 10));
  dds.partition = argv[3];
  const auto engine = static_cast<std::uint32_t>(std::strtoul(argv[4], nullptr, 10));
  try {
    if (mode == "guard") return run_guard(dds, engine);
    if (mode == "cell") return run_cell(dds, engine);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ringguard_dds_peer: %s\n", e.what());
    return 3;
  }
  std::fprintf(stderr, "ringguard_dds_peer: unknown mode '%s'\n", mode.c_str());
  return 2;
}
