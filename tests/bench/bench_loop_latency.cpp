// The real-time loop on the wall clock (issue 7 "Benchmarks"): step compute time (median,
// p99, p99.9) and wake-up latency histogram of the loop at its configured period and RT
// priority, next to cyclictest at the same period and priority on this machine (goal: loop
// p99 latency within 1.5× cyclictest's).
//
// The loop runs the way the daemon runs it: its own thread, prepare_rt_thread() (SCHED_FIFO
// at loop.rt_priority, mlockall, prefaulted stack, affinity when loop.cpu ≥ 0), absolute
// clock_nanosleep deadlines; a second, ordinary thread plays the bus: it publishes encoder
// samples every 100 µs and speed / oil / coolant every 1 ms into the mailbox (1500 rpm). Then
// `cyclictest -m -p <prio> -i <period µs> -l <loops> -h <bins> -q` (package rt-tests) runs for
// the same number of periods; its histogram is parsed and both are printed side by side.
//
//   build/default/tools/ringguard tables -c tests/data/change_indication/engine.toml
//       -o /tmp/ci.h5 --grid 24,9,6,4
//   build/release/tests/bench/ringguard_bench_loop_latency
//       --config tests/data/change_indication/engine.toml --artefact /tmp/ci.h5 --seconds 10
// (each one command line)
//
// A plain program that prints figures (never a test).
#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "config/engine_config_toml.hpp"
#include "ringguard/rt/clock.hpp"
#include "ringguard/rt/loop.hpp"

namespace {
namespace rt = ringguard::rt;

struct Figures {
  std::uint64_t n{0};
  double p50{0}, p90{0}, p99{0}, p999{0}, max{0}, mean{0};
};

// The figures of a loop-statistics histogram (rt/loop_stats.hpp: a percentile is the upper
// edge of the bin holding it), in µs; `max_us` ≥ 0 replaces the histogram's own maximum.
Figures figures(const rt::Histogram& h, double max_us = -1.0) {
  Figures f;
  f.n = h.count();
  f.mean = h.mean_ns() * 1e-3;
  f.p50 = static_cast<double>(h.percentile_ns(0.5)) * 1e-3;
  f.p90 = static_cast<double>(h.percentile_ns(0.9)) * 1e-3;
  f.p99 = static_cast<double>(h.percentile_ns(0.99)) * 1e-3;
  f.p999 = static_cast<double>(h.percentile_ns(0.999)) * 1e-3;
  f.max = max_us >= 0.0 ? max_us : static_cast<double>(h.max_ns()) * 1e-3;
  return f;
}

void print(const char* what, const Figures& f) {
  std::printf(
      "  %-28s n %9llu  mean %7.1f  p50 %6.0f  p90 %6.0f  p99 %6.0f  p99.9 %6.0f  max %7.0f us\n",
      what, static_cast<unsigned long long>(f.n), f.mean, f.p50, f.p90, f.p99, f.p999, f.max);
}

// cyclictest's -h histogram: lines "<us> <count>" (6 digits each), "# Max Latencies: N".
bool run_cyclictest(int prio, long period_us, long loops, std::size_t bins, Figures& f,
                    rt::Histogram& h, std::string& cmd) {
  cmd = "cyclictest -m -p " + std::to_string(prio) + " -i " + std::to_string(period_us) + " -l " +
        std::to_string(loops) + " -h " + std::to_string(bins) + " -q 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return false;
  h.clear();
  double max_us = 0.0;
  char line[512];
  bool any = false;
  while (std::fgets(line, sizeof line, p) != nullptr) {
    unsigned long us = 0;
    unsigned long long count = 0;
    if (line[0] != '#' && std::sscanf(line, "%lu %llu", &us, &count) == 2) {
      // Bin us of cyclictest holds latencies in [us, us + 1) µs: its lower edge as the sample
      // puts it into the same 1 µs bin here.
      for (unsigned long long k = 0; k < count; ++k) h.record(static_cast<std::int64_t>(us) * 1000);
      any = true;
    }
    if (std::strncmp(line, "# Max Latencies:", 16) == 0) max_us = std::atof(line + 16);
  }
  const int rc = pclose(p);
  if (!any || rc != 0) return false;
  f = figures(h, max_us);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config = RINGGUARD_SOURCE_DIR "/tests/data/change_indication/engine.toml";
  std::string artefact;
  double seconds = 10.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--config")
      config = argv[i + 1];
    else if (k == "--artefact")
      artefact = argv[i + 1];
    else if (k == "--seconds")
      seconds = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: %s [--config X.toml] --artefact engine.h5 [--seconds S]\n",
                   argv[0]);
      return 2;
    }
  }
  if (artefact.empty() || !(seconds > 0.0)) {
    std::fprintf(stderr, "usage: %s [--config X.toml] --artefact engine.h5 [--seconds S]\n",
                 argv[0]);
    return 2;
  }
  ringguard::models::EngineConfig cfg;
  try {
    cfg = ringguard::config::load_engine_config(config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  rt::WallClock clock;
  rt::Loop loop(clock);
  if (!loop.configure(cfg, ringguard::config::config_hash(cfg), artefact)) {
    std::fprintf(stderr, "%s\n", loop.error().c_str());
    return 1;
  }
  const long period_us = std::lround(cfg.loop.step_period_s * 1e6);
  const long loops = std::lround(seconds / cfg.loop.step_period_s);
  std::printf("loop: %d ring nodes, period %ld us, SCHED_FIFO priority %d, %.0f s (%ld steps)\n",
              static_cast<int>(loop.estimator().ring().h_min_m().size()), period_us,
              cfg.loop.rt_priority, seconds, loops);

  std::atomic<bool> stop{false};
  std::atomic<bool> ready{false};
  // The bus: encoder every period, speed / oil / coolant every 10 periods.
  std::thread bus([&] {
    while (!ready.load()) std::this_thread::yield();
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    long k = 0;
    const double rpm = 1500.0;
    const std::int64_t t0 = clock.now_ns();
    while (!stop.load(std::memory_order_relaxed)) {
      const std::int64_t now = clock.now_ns();
      const double t = static_cast<double>(now - t0) * 1e-9;
      loop.mailbox().publish_encoder({now, std::fmod(6.0 * rpm * t, 720.0)});
      if (k % 10 == 0) {
        loop.mailbox().publish_speed({now, rpm});
        loop.mailbox().publish_oil_temperature({now, 353.15});
        loop.mailbox().publish_coolant_temperature({now, 343.15});
      }
      ++k;
      next.tv_nsec += period_us * 1000;
      while (next.tv_nsec >= 1000000000) next.tv_nsec -= 1000000000, ++next.tv_sec;
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
  });
  // A consumer drains the queues (as the publisher threads do).
  std::thread drain([&] {
    rt::Telemetry t;
    rt::GuardStatus s;
    rt::HealthRecord h;
    rt::GuardEvent e;
    while (!stop.load(std::memory_order_relaxed)) {
      while (loop.telemetry_queue().try_pop(t)) {
      }
      while (loop.status_queue().try_pop(s)) {
      }
      while (loop.health_queue().try_pop(h)) {
      }
      while (loop.event_queue().try_pop(e)) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  rt::RtThreadReport report;
  std::uint64_t steps = 0;
  std::thread rt_thread([&] {
    report = rt::prepare_rt_thread(cfg.loop);
    ready.store(true);
    loop.activate();
    for (long i = 0; i < loops; ++i) {
      if (!loop.cycle()) break;
      ++steps;
    }
    stop.store(true);
  });
  rt_thread.join();
  bus.join();
  drain.join();
  for (const auto& w : report.warnings) std::printf("  warning: %s\n", w.c_str());
  std::printf(
      "  rt thread: SCHED_FIFO %s, memory locked %s, pinned %s, stack prefaulted %s, "
      "cpu_dma_latency %s\n",
      report.fifo ? "yes" : "no", report.memory_locked ? "yes" : "no", report.pinned ? "yes" : "no",
      report.stack_prefaulted ? "yes" : "no",
      report.cpu_latency_held ? (std::to_string(cfg.loop.cpu_dma_latency_us) + " us").c_str()
                              : "not held");
  const rt::LoopStats& st = loop.stats();
  const double w_us = static_cast<double>(st.wake_latency().bin_width_ns()) * 1e-3;
  const Figures lat = figures(st.wake_latency());
  const Figures cpu = figures(st.compute_time());
  std::printf(
      "  steps %llu, overruns %llu, skipped periods %llu, estimator steps %llu, held %llu\n",
      static_cast<unsigned long long>(steps),
      static_cast<unsigned long long>(st.counters().overruns),
      static_cast<unsigned long long>(st.counters().skipped_periods),
      static_cast<unsigned long long>(loop.counters().estimator_steps),
      static_cast<unsigned long long>(loop.counters().held_steps));
  print("loop step compute time", cpu);
  print("loop wake-up latency", lat);
  Figures cyc;
  std::string cmd;
  rt::Histogram cyc_hist(1000, static_cast<std::size_t>(cfg.loop.histogram_bins));
  const bool have_cyc =
      run_cyclictest(cfg.loop.rt_priority, period_us, loops,
                     static_cast<std::size_t>(cfg.loop.histogram_bins), cyc, cyc_hist, cmd);
  if (have_cyc) {
    print("cyclictest latency", cyc);
    std::printf("  (%s)\n", cmd.c_str());
    std::printf("  loop p99 / cyclictest p99 = %.2f (goal <= 1.5)\n",
                cyc.p99 > 0 ? lat.p99 / cyc.p99 : 0.0);
  } else {
    std::printf("  cyclictest not run (%s failed; package rt-tests)\n", cmd.c_str());
  }
  // Both histograms in 5 µs buckets up to 100 µs, then the rest.
  std::printf("  wake-up latency histogram, share of wake-ups (us: loop / cyclictest)\n");
  const auto share = [](const std::vector<std::uint64_t>& b, double width_us, double lo,
                        double hi) {
    std::uint64_t n = 0, in = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      n += b[i];
      const double x = static_cast<double>(i) * width_us;
      if (x >= lo && x < hi) in += b[i];
    }
    return n > 0 ? 100.0 * static_cast<double>(in) / static_cast<double>(n) : 0.0;
  };
  for (double lo = 0.0; lo < 100.0; lo += 5.0) {
    std::printf("    [%3.0f, %3.0f)  %7.3f %%  %7.3f %%\n", lo, lo + 5.0,
                share(st.wake_latency().bins(), w_us, lo, lo + 5.0),
                have_cyc ? share(cyc_hist.bins(), 1.0, lo, lo + 5.0) : 0.0);
  }
  std::printf("    [100,  inf)  %7.3f %%  %7.3f %%\n",
              share(st.wake_latency().bins(), w_us, 100.0, 1e12),
              have_cyc ? share(cyc_hist.bins(), 1.0, 100.0, 1e12) : 0.0);
  return 0;
}
