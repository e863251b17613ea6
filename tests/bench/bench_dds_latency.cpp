// DDS publish → receive latency of the ring-film topic on loopback (issue 8), beside ddsperf
// on the same machine, domain and configuration. A plain program that prints figures; never
// a test.
//
//   ringguard_bench_dds_latency [samples]        (default 10000)
//
// Two processes (this program spawns itself as the pong), CycloneBus on the shipped loopback
// configuration, one domain (kDomain) and a partition of its own:
//   ping (guard side)  publish(RingFilm) with time_ns = CLOCK_MONOTONIC, then waits for the
//                      pong's answer before the next one (as ddsperf ping does);
//   pong (cell side)   on_ring_film: one-way latency = now − time_ns (CLOCK_MONOTONIC is the
//                      same clock in both processes of one host), answers at once with an
//                      EngineState carrying the film's sequence number and time;
//   ping               round trip = now − time_ns when the answer arrives.
// Each figure covers the whole ringguard path: publish() → lock-free queue → publisher thread
// → dds_write → UDP on lo → waitset thread → dds_take → conversion → handler. Then a 1 kHz
// stream (no waiting) for the one-way figure at the telemetry's own pace.
// Then `ddsperf -D 5 pong` and `ddsperf -D 5 ping` (its default topic, and size 1k ≈ a ring
// film) with CYCLONEDDS_URI set to the same loopback configuration, on kDdsperfDomain; its
// per-second lines are printed as they come. ddsperf's figures are round trip / 2 (its
// process_pong records (now − source timestamp) / 2), in µs: compare them with our
// "round trip / 2" line. ddsperf answers in a listener (no thread hand-off).
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds_support.hpp"
#include "ringguard/bus/dds_cyclone.hpp"

namespace {

using namespace ringguard::test::dds;  // NOLINT(google-build-using-namespace)

constexpr std::uint32_t kDomain = 220;
constexpr std::uint32_t kDdsperfDomain = 221;
constexpr std::uint32_t kEngine = 4242;

std::int64_t mono_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void print_percentiles(const char* what, std::vector<std::int64_t> v) {
  if (v.empty()) {
    std::printf("%-44s no samples\n", what);
    return;
  }
  std::sort(v.begin(), v.end());
  const auto at = [&](double p) {
    // Nearest rank on [0, n − 1].
    const auto i = static_cast<std::size_t>(std::lround(p * static_cast<double>(v.size() - 1)));
    return static_cast<double>(v[i]) / 1000.0;
  };
  std::printf("%-44s n %6zu  median %7.1f  p99 %7.1f  p99.9 %7.1f  max %8.1f us\n", what, v.size(),
              at(0.5), at(0.99), at(0.999), static_cast<double>(v.back()) / 1000.0);
  std::fflush(stdout);
}

// ---- pong ----------------------------------------------------------------------------
class Pong : public BusHandler {
 public:
  void attach(Bus* bus) { bus_ = bus; }
  void on_ring_film(const RingFilm& f) noexcept override {
    const std::int64_t now = mono_ns();
    if (f.film_ratio_node == 1) {  // the stream: not answered
      stream_.push_back(now - f.time_ns);
      return;
    }
    if (f.sequence_number > 0) one_way_.push_back(now - f.time_ns);  // seq 0: warm-up
    EngineState e;
    e.sequence_number = f.sequence_number;
    e.time_ns = f.time_ns;
    if (bus_ != nullptr) (void)bus_->publish(e);
  }
  std::vector<std::int64_t> one_way_, stream_;

 private:
  Bus* bus_{nullptr};
};

int run_pong(const std::string& partition) {
  CycloneConfig dds;
  dds.domain_id = kDomain;
  dds.partition = partition;
  Pong pong;
  pong.one_way_.reserve(1 << 20);
  pong.stream_.reserve(1 << 20);
  {
    BusConfig cfg = cell_bus_config(kEngine);
    cfg.telemetry_deadline_ns = 0;
    cfg.input_deadline_ns = 0;
    CycloneBus bus(dds, cfg, pong);
    pong.attach(&bus);
    std::puts("PONG_READY");
    std::fflush(stdout);
    std::string line;
    while (std::getline(std::cin, line) && line != "report") {
    }
    pong.attach(nullptr);
  }  // the bus (and its receive thread) is gone: the vectors are ours alone
  print_percentiles("one-way, ping-pong (pong's view)", pong.one_way_);
  print_percentiles("one-way, 1 kHz stream", pong.stream_);
  std::puts("PONG_DONE");
  std::fflush(stdout);
  return 0;
}

// ---- ping ----------------------------------------------------------------------------
class Ping : public BusHandler {
 public:
  void on_engine_state(const EngineState& e) noexcept override {
    const std::int64_t now = mono_ns();
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (awaited_ != 0 && e.sequence_number == awaited_) {
        rtt_.push_back(now - e.time_ns);
        awaited_ = 0;
      }
    }
    cv_.notify_one();
  }
  // Sends film `seq` and waits for its answer (false after 1 s: lost, best effort).
  bool ping(Bus& bus, std::uint64_t seq, RingFilm& film) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      awaited_ = seq;
    }
    film.sequence_number = seq;
    film.film_ratio_node = 0;
    film.time_ns = mono_ns();
    if (bus.publish(film) != PublishStatus::kOk) return false;
    std::unique_lock<std::mutex> lock(mu_);
    return cv_.wait_for(lock, std::chrono::seconds(1), [&] { return awaited_ == 0; });
  }
  std::vector<std::int64_t> rtt_;

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::uint64_t awaited_{0};
};

void run_ddsperf() {
  // ddsperf reads the configuration from CYCLONEDDS_URI (XML text is accepted there).
  ::setenv("CYCLONEDDS_URI", loopback_config_xml().c_str(), 1);
  const std::string domain = std::to_string(kDdsperfDomain);
  for (const char* size : {"", "1k"}) {
    std::printf(
        "\nddsperf -i %s -D 5 ping%s%s   (beside: ddsperf -i %s -D 7 pong; round trip / 2)\n",
        domain.c_str(), *size ? " size " : "", size, domain.c_str());
    std::fflush(stdout);
    ChildProcess pong({"/usr/bin/ddsperf", "-i", domain, "-D", "7", "pong"});
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    std::vector<std::string> args{"/usr/bin/ddsperf", "-i", domain, "-D", "5", "ping"};
    if (*size) {
      args.emplace_back("size");
      args.emplace_back(size);
    }
    ChildProcess ping(args);
    while (auto line = ping.read_line(std::chrono::seconds(10))) {
      if (line->find(" mean ") != std::string::npos) std::printf("  %s\n", line->c_str());
    }
    (void)ping.wait_exit(std::chrono::seconds(10));
    (void)pong.wait_exit(std::chrono::seconds(10));
  }
  ::unsetenv("CYCLONEDDS_URI");
}

int run_ping(std::size_t samples) {
  const std::string partition = unique_partition();
  std::printf("ringguard DDS latency, ring film (%zu B as C struct) on lo, Cyclone DDS %s\n",
              sizeof(RingFilm), "0.10");
  std::printf("domain %u, partition %s, %zu ping-pong samples\n\n", kDomain, partition.c_str(),
              samples);
  std::fflush(stdout);
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return 1;
  self[n] = '\0';
  ChildProcess child({self, "--pong", partition});
  if (!child.expect_line("PONG_READY", std::chrono::seconds(10))) {
    std::fprintf(stderr, "the pong process did not start\n");
    return 1;
  }
  CycloneConfig dds;
  dds.domain_id = kDomain;
  dds.partition = partition;
  Ping ping;
  ping.rtt_.reserve(samples);
  std::size_t lost = 0;
  {
    BusConfig cfg = guard_bus_config(kEngine);
    cfg.telemetry_deadline_ns = 0;
    cfg.input_deadline_ns = 0;
    CycloneBus bus(dds, cfg, ping);
    if (!eventually([&] {
          return bus.counters(Topic::kRingFilm).matched >= 1 &&
                 bus.counters(Topic::kEngineState).matched >= 1;
        })) {
      std::fprintf(stderr, "no match with the pong process\n");
      return 1;
    }
    RingFilm film = ring_film(1);
    film.sequence_number = 0;
    film.film_ratio_node = 0;        // node 0: answered (ping-pong); node 1 marks the stream
    for (int i = 0; i < 200; ++i) {  // warm-up: discovery settles, caches are hot
      film.time_ns = mono_ns();
      (void)bus.publish(film);
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    for (std::uint64_t seq = 1; seq <= samples; ++seq) lost += ping.ping(bus, seq, film) ? 0 : 1;
    // The stream: 1 kHz for the one-way figure without waiting for answers.
    film.film_ratio_node = 1;
    const std::int64_t t0 = mono_ns();
    for (std::uint64_t k = 1; k <= samples; ++k) {
      const std::int64_t due = t0 + static_cast<std::int64_t>(k) * 1'000'000;
      while (mono_ns() < due) std::this_thread::sleep_for(std::chrono::microseconds(50));
      film.sequence_number = samples + k;
      film.time_ns = mono_ns();
      (void)bus.publish(film);
    }
    (void)bus.flush(5'000'000'000);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::printf("ringguard (CycloneBus publish → handler, two processes):\n");
  print_percentiles("round trip, ping-pong", ping.rtt_);
  std::vector<std::int64_t> half(ping.rtt_);
  for (auto& v : half) v /= 2;
  print_percentiles("round trip / 2", half);
  std::printf("%-44s %zu\n", "lost (no answer within 1 s)", lost);
  child.write_line("report");
  std::vector<std::string> lines;
  (void)child.expect_line("PONG_DONE", std::chrono::seconds(10), &lines);
  for (const std::string& l : lines) {
    if (l != "PONG_DONE") std::printf("%s\n", l.c_str());
  }
  (void)child.wait_exit(std::chrono::seconds(10));
  run_ddsperf();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--pong") return run_pong(argv[2]);
  std::size_t samples = 10000;
  if (argc == 2) samples = static_cast<std::size_t>(std::strtoul(argv[1], nullptr, 10));
  if (samples < 1) samples = 1;
  return run_ping(samples);
}
