// `ringguard monitor`: a live terminal view of one guard (or every guard of a domain) over
// DDS (issue 9): the guard levels of all 15 quantities (a late joiner gets them at once: the
// status topic is transient-local), the minimum film and where, the wear rate, the sapphire
// risk, the loop's health and the heartbeat's liveliness. Read-only: it subscribes and
// publishes nothing. Redraws every --period seconds (ANSI clear; --plain appends instead).
//
// Exit codes: 0 stopped (SIGINT/SIGTERM, --duration, or --once printed); 1 --once saw no
// complete guard status within --timeout, or the DDS participant could not be created;
// 2 bad options.
#include <csignal>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "commands.hpp"
#include "ringguard/bus/dds_cyclone.hpp"

namespace ringguard::cli {

namespace {

namespace dds = bus::dds;

struct MonitorOptions {
  int domain{0};
  std::uint32_t engine_id{1};
  bool all{false};
  std::string partition{"ringguard"};
  std::string config;
  double period_s{0.5};
  double duration_s{0.0};
  bool once{false};
  double timeout_s{10.0};
  bool plain{false};
};

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

const char* level_name(dds::GuardLevel l) {
  switch (l) {
    case dds::GuardLevel::kOk:
      return "OK";
    case dds::GuardLevel::kWarn:
      return "WARN";
    case dds::GuardLevel::kAlarm:
      return "ALARM";
    case dds::GuardLevel::kShutdown:
      return "SHUTDOWN";
  }
  return "?";
}

const char* reason_name(dds::GuardReason r) {
  static constexpr const char* kNames[] = {"exceeded",
                                           "cleared",
                                           "invalid_value",
                                           "input_invalid",
                                           "input_restored",
                                           "loop_overruns",
                                           "loop_recovered",
                                           "reset",
                                           "reset_refused",
                                           "bus_fault",
                                           "-"};
  const auto i = static_cast<std::size_t>(r);
  return i < std::size(kNames) ? kNames[i] : "?";
}

// What one engine's guard last said.
struct EngineView {
  std::array<dds::GuardStatus, dds::kGuardQuantityCount> status{};
  std::array<bool, dds::kGuardQuantityCount> have{};
  dds::RingFilm film{};
  bool have_film{false};
  dds::WearState wear{};
  bool have_wear{false};
  dds::SapphireRisk risk{};
  bool have_risk{false};
  dds::LoopStatistics stats{};
  bool have_stats{false};
  dds::Heartbeat heartbeat{};
  std::chrono::steady_clock::time_point heartbeat_at{};
  std::uint64_t heartbeats{0};
  [[nodiscard]] bool complete() const {
    for (bool h : have) {
      if (!h) return false;
    }
    return true;
  }
};

class Viewer final : public dds::BusHandler {
 public:
  void on_guard_status(const dds::GuardStatus& m) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    EngineView& v = engines_[m.engine_id];
    const auto q = static_cast<std::size_t>(m.quantity);
    if (q < v.status.size()) {
      v.status[q] = m;
      v.have[q] = true;
    }
  }
  void on_ring_film(const dds::RingFilm& m) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    engines_[m.engine_id].film = m;
    engines_[m.engine_id].have_film = true;
  }
  void on_wear_state(const dds::WearState& m) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    engines_[m.engine_id].wear = m;
    engines_[m.engine_id].have_wear = true;
  }
  void on_sapphire_risk(const dds::SapphireRisk& m) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    engines_[m.engine_id].risk = m;
    engines_[m.engine_id].have_risk = true;
  }
  void on_loop_statistics(const dds::LoopStatistics& m) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    engines_[m.engine_id].stats = m;
    engines_[m.engine_id].have_stats = true;
  }
  void on_heartbeat(const dds::Heartbeat& m) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    EngineView& v = engines_[m.engine_id];
    v.heartbeat = m;
    v.heartbeat_at = std::chrono::steady_clock::now();
    ++v.heartbeats;
  }
  void on_event(const dds::BusEvent& e) noexcept override {
    std::lock_guard<std::mutex> g(m_);
    if (e.kind == dds::BusEventKind::kLivelinessChanged && e.topic == dds::Topic::kHeartbeat &&
        e.alive == 0 && e.not_alive > 0) {
      ++liveliness_lost_;  // the guard's heartbeat writer stopped asserting itself
    }
  }

  [[nodiscard]] bool any_complete() const {
    std::lock_guard<std::mutex> g(m_);
    for (const auto& [id, v] : engines_) {
      if (v.complete()) return true;
    }
    return false;
  }

  [[nodiscard]] std::string render(double age_s) const {
    std::lock_guard<std::mutex> g(m_);
    std::string out;
    char b[256];
    std::snprintf(b, sizeof b, "ringguard monitor — %zu engine(s), %.1f s\n", engines_.size(),
                  age_s);
    out += b;
    if (engines_.empty()) out += "  (no guard seen yet)\n";
    const auto now = std::chrono::steady_clock::now();
    for (const auto& [id, v] : engines_) {
      dds::GuardLevel overall = dds::GuardLevel::kOk;
      for (std::size_t q = 0; q < v.status.size(); ++q) {
        if (v.have[q] && v.status[q].overall_level > overall) overall = v.status[q].overall_level;
      }
      const double hb_age =
          v.heartbeats == 0 ? -1.0 : std::chrono::duration<double>(now - v.heartbeat_at).count();
      std::snprintf(
          b, sizeof b, "\nengine %u   guard %s   heartbeat %s\n", id, level_name(overall),
          hb_age < 0 ? "none yet"
          : hb_age < 0.5
              ? "alive"
              : ("LOST " + std::to_string(static_cast<int>(hb_age * 1000)) + " ms").c_str());
      out += b;
      for (std::size_t q = 0; q < v.status.size(); ++q) {
        if (!v.have[q]) {
          std::snprintf(b, sizeof b, "  %-28s (not received)\n",
                        dds::guard_quantity_name(static_cast<dds::GuardQuantity>(q)));
        } else {
          const dds::GuardStatus& s = v.status[q];
          std::snprintf(b, sizeof b, "  %-28s %-8s%s %-15s %.6g\n",
                        dds::guard_quantity_name(s.quantity), level_name(s.level),
                        s.latched ? "*" : " ", reason_name(s.reason), s.value);
        }
        out += b;
      }
      if (v.have_film) {
        double h_min = INFINITY;
        std::size_t at = 0;
        for (std::size_t i = 0; i < v.film.node_count; ++i) {
          if (v.film.h_min_m[i] < h_min) {
            h_min = v.film.h_min_m[i];
            at = i;
          }
        }
        std::snprintf(b, sizeof b,
                      "  film   min h/σ %.3f at node %u, thinnest %.3f µm at node %zu "
                      "(%u nodes), crank %.1f°, %.0f rpm\n",
                      v.film.film_ratio_min, v.film.film_ratio_node, h_min * 1e6, at,
                      v.film.node_count, v.film.crank_angle_deg, v.film.speed_rpm);
        out += b;
      }
      if (v.have_wear) {
        std::snprintf(b, sizeof b,
                      "  wear   rate %.3g m/s at node %u, bore max %.3g m, asperity share %.3f, "
                      "friction %.1f W\n",
                      v.wear.wear_rate_max_m_per_s, v.wear.wear_rate_node, v.wear.bore_wear_max_m,
                      v.wear.asperity_share, v.wear.friction_power_W);
        out += b;
      }
      if (v.have_risk) {
        std::snprintf(b, sizeof b,
                      "  sapphire risk %.3f (criterion %u, FE node %d), max %.2f K, ΔT %.2f K, "
                      "stress ratio %.3f\n",
                      v.risk.risk_index, static_cast<unsigned>(v.risk.criterion), v.risk.risk_node,
                      v.risk.surface_temperature_max_K, v.risk.through_wall_delta_K,
                      v.risk.stress_ratio);
        out += b;
      }
      if (v.have_stats) {
        std::snprintf(b, sizeof b,
                      "  loop   %llu steps, %llu overruns, wake-up p99 %.1f µs, compute p99 "
                      "%.1f µs%s\n",
                      static_cast<unsigned long long>(v.stats.steps),
                      static_cast<unsigned long long>(v.stats.overruns),
                      static_cast<double>(v.stats.latency_p99_ns) * 1e-3,
                      static_cast<double>(v.stats.compute_p99_ns) * 1e-3,
                      v.stats.escalated ? ", ESCALATED" : "");
        out += b;
      }
    }
    if (liveliness_lost_ > 0) {
      std::snprintf(b, sizeof b, "\nheartbeat liveliness lost %llu time(s)\n",
                    static_cast<unsigned long long>(liveliness_lost_));
      out += b;
    }
    return out;
  }

 private:
  mutable std::mutex m_;
  std::map<std::uint32_t, EngineView> engines_;
  std::uint64_t liveliness_lost_{0};
};

int run_monitor(const MonitorOptions& o) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Viewer viewer;
  std::unique_ptr<dds::CycloneBus> bus;
  try {
    dds::CycloneConfig c;
    c.domain_id = static_cast<std::uint32_t>(o.domain);
    c.partition = o.partition;
    c.xml = o.config;
    dds::BusConfig b = dds::cell_bus_config(o.engine_id);
    b.writes = dds::TopicSet{};  // read-only
    b.all_engines = o.all;
    bus = std::make_unique<dds::CycloneBus>(c, b, viewer);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ringguard monitor: %s\n", e.what());
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (o.once) {
    while (!viewer.any_complete() && elapsed() < o.timeout_s && !g_stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!viewer.any_complete()) {
      std::fprintf(stderr,
                   "ringguard monitor: no complete guard status on domain %d (engine %s, "
                   "partition %s) within %.1f s\n",
                   o.domain, o.all ? "any" : std::to_string(o.engine_id).c_str(),
                   o.partition.c_str(), o.timeout_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // telemetry catches up
    std::fputs(viewer.render(elapsed()).c_str(), stdout);
    return 0;
  }
  while (!g_stop.load() && (o.duration_s <= 0.0 || elapsed() < o.duration_s)) {
    const std::string screen = viewer.render(elapsed());
    if (!o.plain) std::fputs("\x1b[H\x1b[2J", stdout);
    std::fputs(screen.c_str(), stdout);
    if (o.plain) std::fputs("----\n", stdout);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::duration<double>(o.period_s));
  }
  return 0;
}

}  // namespace

void add_monitor(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* sub = app.add_subcommand(
      "monitor",
      "Live terminal view of a running guard over DDS: the levels of all 15 guarded "
      "quantities (late-joining: the current status arrives at once), minimum film and "
      "where, wear rate, sapphire risk, loop health and heartbeat. Read-only.\n"
      "Exit codes: 0 stopped or --once printed; 1 nothing complete within --timeout (--once) "
      "or DDS setup failed; 2 bad options.");
  sub->add_option("--dds-domain", o->domain, "DDS domain id of the guard (0 … 230)")
      ->check(CLI::Range(0, 230))
      ->capture_default_str();
  sub->add_option("--engine-id", o->engine_id, "the guard's engine id (≥ 1)")
      ->check(CLI::Range(1U, 0xFFFFFFFFU))
      ->capture_default_str();
  sub->add_flag("--all", o->all, "every engine of the domain (a fleet view)");
  sub->add_option("--dds-partition", o->partition, "DDS partition")->capture_default_str();
  sub->add_option("--dds-config", o->config,
                  "Cyclone DDS configuration (XML or file://); default: loopback only");
  sub->add_option("--period", o->period_s, "seconds between redraws")
      ->check(CLI::Range(0.05, 60.0))
      ->capture_default_str();
  sub->add_option("--duration", o->duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::Range(0.0, 1e9));
  sub->add_flag("--once", o->once,
                "wait for a complete guard status, print one view and exit (scripts, tests)");
  sub->add_option("--timeout", o->timeout_s, "--once: seconds to wait")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  sub->add_flag("--plain", o->plain, "append views instead of redrawing (logs, no terminal)");
  sub->callback([o, &exit_code] { exit_code = run_monitor(*o); });
}

}  // namespace ringguard::cli
