#include "daemon.hpp"

#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <thread>

#include "can_adapter.hpp"
#include "config/engine_config_toml.hpp"
#include "dds_adapter.hpp"
#include "embedded_config.hpp"
#include "ringguard/rt/clock.hpp"
#include "ringguard/rt/loop.hpp"
#include "ringguard/rt/session_log.hpp"
#include "ringguard/rt/wear_state.hpp"
#include "sd_notify.hpp"
#include "session_record.hpp"

namespace ringguard::daemon {

namespace {

bool g_quiet = false;
constexpr std::size_t kThreadStackBytes = std::size_t{1} << 20;

[[gnu::format(printf, 1, 2)]] void say(const char* fmt, ...) {
  if (g_quiet) return;
  std::va_list ap;
  va_start(ap, fmt);
  std::fputs("ringguardd: ", stderr);
  std::vfprintf(stderr, fmt, ap);
  std::fputc('\n', stderr);
  va_end(ap);
}

[[gnu::format(printf, 1, 2)]] void complain(const char* fmt, ...) {
  std::va_list ap;
  va_start(ap, fmt);
  std::fputs("ringguardd: ", stderr);
  std::vfprintf(stderr, fmt, ap);
  std::fputc('\n', stderr);
  va_end(ap);
}

// The loop's clock (rt::WallClock: CLOCK_MONOTONIC), for the non-RT threads' timing.
std::int64_t monotonic_ns() {
  thread_local rt::WallClock clock;
  return clock.now_ns();
}

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y%m%dT%H%M%SZ", &tm);
  return b;
}

bool load(const DaemonOptions& o, models::EngineConfig& cfg) {
  try {
    cfg = o.config_path.empty()
              ? config::load_engine_config_text(kEmbeddedConfigToml, kEmbeddedConfigName)
              : config::load_engine_config(o.config_path);
    return true;
  } catch (const config::ConfigError& e) {
    complain("the configuration cannot be used:\n%s", e.what());
    return false;
  }
}

// Sleeps to an absolute CLOCK_MONOTONIC time, waking at least every 50 ms to look at `stop`.
// False when stopped first.
bool sleep_until(std::int64_t t_ns, const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    const std::int64_t now = monotonic_ns();
    if (now >= t_ns) return true;
    const std::int64_t to = std::min(t_ns, now + 50'000'000);
    timespec ts{static_cast<time_t>(to / 1000000000), static_cast<long>(to % 1000000000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
  return false;
}

// The session-log player: every sample at its time (the log shifted onto the loop's clock by
// the caller), published and recorded.
void play(const rt::SessionLog& log, rt::InputMailbox& mb, SessionRecord* rec,
          const std::atomic<bool>& stop, std::atomic<std::uint64_t>& played) {
  std::int64_t last_flush = monotonic_ns();
  std::string line;
  for (const rt::SessionEntry& e : log.entries) {  // the log is on the loop's clock already
    if (!sleep_until(e.time_ns, stop)) break;
    rt::publish(log, e, mb);
    line.clear();
    if (rec != nullptr) rt::append_session_line(line, rec->origin_ns(), log, e);
    if (rec != nullptr) rec->append_inputs(line);
    played.fetch_add(1, std::memory_order_relaxed);
    const std::int64_t now = monotonic_ns();
    if (rec != nullptr && now - last_flush > 1'000'000'000) {
      rec->flush_inputs();
      last_flush = now;
    }
  }
  if (rec != nullptr) rec->flush_inputs();
}

// What the output thread shares with main (for STATUS and the summary).
struct Shared {
  std::mutex m;
  rt::GuardLevel level{rt::GuardLevel::kOk};
  std::uint64_t telemetry{0}, statuses{0}, events{0};
  std::uint64_t overruns{0};
  std::uint64_t state_saves{0}, state_save_failures{0};
};

rt::WearState state_from(const rt::WearSnapshot& s, const std::string& hash, std::uint32_t nodes,
                         std::uint32_t cells) {
  rt::WearState w;
  w.config_hash = hash;
  w.nodes = nodes;
  w.bore_cells = cells;
  w.running_s = s.running_s;
  w.steps = s.step;
  w.saved_unix_s = static_cast<std::int64_t>(std::time(nullptr));
  w.bore_wear_m = s.bore_wear_m;
  w.ring_wear_m = s.ring_wear_m;
  return w;
}

}  // namespace

int run_daemon(const DaemonOptions& o) {
  g_quiet = o.quiet;
  models::EngineConfig cfg;
  if (!load(o, cfg)) return 2;
  const std::string hash = config::config_hash(cfg);
  const std::string cfg_name = o.config_path.empty() ? kEmbeddedConfigName : o.config_path;

  rt::SessionLog log;
  if (!o.input_log.empty()) {
    rt::SessionLogResult r = rt::read_session_log(o.input_log);
    if (!r.ok) {
      complain("%s", r.error.c_str());
      return 2;
    }
    log = std::move(r.log);
  }

  // Signals: blocked in every thread (the mask is inherited), taken by main alone.
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGTERM);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  // Every thread made from here on (ours and Cyclone's) gets a 1 MiB stack instead of
  // RLIMIT_STACK's 8 MiB: with mlockall(MCL_FUTURE) each new stack is locked and resident
  // whole. 1 MiB is four times the RT thread's prefaulted 256 KiB.
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) == 0) {
    if (pthread_attr_setstacksize(&attr, kThreadStackBytes) != 0 ||
        pthread_setattr_default_np(&attr) != 0) {
      say("warning: could not set the default thread stack size; threads keep RLIMIT_STACK");
    }
    pthread_attr_destroy(&attr);
  }

  rt::WallClock clock;
  rt::Loop loop(clock);
  say("configuration %s (hash %s), artefact %s", cfg_name.c_str(), hash.c_str(),
      o.artefact_path.c_str());
  if (!loop.configure(cfg, hash, o.artefact_path)) {
    complain("%s", loop.error().c_str());
    return 1;
  }
  loop.keep_wear_snapshots(!o.state_path.empty());
  if (!loop.activate()) {
    complain("activate: %s", loop.error().c_str());
    return 1;
  }
  const auto nodes = static_cast<std::uint32_t>(loop.estimator().ring().ring_wear_m().size());
  const auto cells =
      nodes == 0 ? 0U
                 : static_cast<std::uint32_t>(loop.estimator().ring().bore_wear_m().size() / nodes);

  // Restore the wear state.
  if (!o.state_path.empty()) {
    rt::WearState ws;
    const rt::WearStateResult r = rt::load_wear_state(o.state_path, ws);
    switch (r.status) {
      case rt::WearStateStatus::kMissing:
        say("%s", r.message.c_str());
        break;
      case rt::WearStateStatus::kUnreadable:
        complain("%s; refusing to start (the wear history would be lost)", r.message.c_str());
        return 1;
      case rt::WearStateStatus::kCorrupt: {
        std::string err;
        const std::string aside = rt::set_aside_wear_state(o.state_path, err);
        complain("%s; not trusted, set aside as %s; starting with no accumulated wear",
                 r.message.c_str(),
                 aside.empty() ? ("(failed: " + err + ")").c_str() : aside.c_str());
        if (aside.empty()) return 1;
        break;
      }
      case rt::WearStateStatus::kOk: {
        const std::string why = rt::wear_state_mismatch(ws, hash, nodes, cells);
        std::string err;
        if (!why.empty()) {
          const std::string aside = rt::set_aside_wear_state(o.state_path, err);
          complain("%s: %s; set aside as %s; starting with no accumulated wear",
                   o.state_path.c_str(), why.c_str(), aside.c_str());
          if (aside.empty()) return 1;
        } else if (!loop.restore_wear(ws, err)) {
          complain("%s: %s", o.state_path.c_str(), err.c_str());
          return 1;
        } else {
          say("restored %s", r.message.c_str());
        }
        break;
      }
    }
  }

  const std::int64_t origin_ns = clock.now_ns();
  std::unique_ptr<SessionRecord> rec;
  if (!o.record_root.empty()) {
    rec = std::make_unique<SessionRecord>(
        (std::filesystem::path(o.record_root) / utc_stamp()).string(), origin_ns);
    if (!rec->ok()) {
      complain("%s", rec->error().c_str());
      return 1;
    }
    say("session record in %s", rec->folder().c_str());
  }

  const bool inputs_from_can = o.input_log.empty() && !o.can_interface.empty();
  const bool inputs_from_dds = o.input_log.empty() && o.can_interface.empty() && o.dds_domain >= 0;
  std::unique_ptr<DdsAdapter> dds;
  if (o.dds_domain >= 0) {
    dds = std::make_unique<DdsAdapter>(loop, rec.get(), inputs_from_dds);
    std::string err;
    if (!dds->open(static_cast<std::uint32_t>(o.dds_domain), o.engine_id, o.dds_config,
                   o.dds_partition, err)) {
      complain("%s", err.c_str());
      return 1;
    }
    say("DDS domain %d, engine %u (%s)%s", o.dds_domain, o.engine_id,
        o.dds_config.empty() ? "loopback configuration" : o.dds_config.c_str(),
        inputs_from_dds ? ", inputs from engine state and commands" : ", outputs only");
  }
  std::unique_ptr<CanAdapter> can;
  if (!o.can_interface.empty()) {
    can = std::make_unique<CanAdapter>(o.can_interface, loop, rec.get());
    std::string err;
    if (!can->open(err)) {
      complain("%s", err.c_str());
      return 1;
    }
    say("CAN on %s: outputs 0x0A0/0x0A1/0x180-0x183%s", o.can_interface.c_str(),
        inputs_from_can ? ", inputs 0x100/0x101/0x110/0x0A8" : " (inputs from --input)");
  }

  SdNotifier sd;
  std::atomic<bool> stop_rt{false}, stop_io{false}, rt_ready{false};
  rt::RtThreadReport report;
  std::thread rt_thread([&] {
    report = rt::prepare_rt_thread(cfg.loop);
    rt_ready.store(true, std::memory_order_release);
    loop.run(stop_rt);
  });
  while (!rt_ready.load(std::memory_order_acquire)) std::this_thread::yield();
  for (const std::string& w : report.warnings) say("warning: %s", w.c_str());

  Shared shared;
  std::thread out_thread([&] {
    // 1 ms: a guard change reaches the buses within a millisecond of the step that made it
    // (at 10 ms the SHUTDOWN frame waited up to 10 ms for this thread).
    const auto period = std::chrono::milliseconds(1);
    std::int64_t last_flush = monotonic_ns(), last_save = monotonic_ns();
    rt::Telemetry t;
    rt::GuardStatus s;
    rt::GuardEvent e;
    rt::HealthRecord h;
    for (;;) {
      const bool stopping = stop_io.load(std::memory_order_acquire);
      std::uint64_t nt = 0, ns = 0, ne = 0, nh = 0;
      rt::GuardLevel level = rt::GuardLevel::kOk;
      bool have_level = false;
      std::uint64_t overruns = 0;
      while (loop.event_queue().try_pop(e)) {  // first: the reasons of the states below
        if (rec) rec->add(e);
        if (can) can->on_event(e);
        if (dds) dds->on_event(e);
        say("guard: %s %s → %s (%s, value %.6g)", rt::quantity_name(e.quantity),
            rt::guard_level_name(e.from), rt::guard_level_name(e.to),
            rt::guard_reason_name(e.reason), e.value);
        ++ne;
      }
      while (loop.telemetry_queue().try_pop(t)) {
        if (rec) rec->add(t);
        if (can) can->on_telemetry(t);
        if (dds) dds->on_telemetry(t);
        ++nt;
      }
      while (loop.status_queue().try_pop(s)) {
        if (rec) rec->add(s);
        if (can) can->on_status(s);
        if (dds) dds->on_status(s);
        level = s.overall;
        have_level = true;
        ++ns;
      }
      while (loop.health_queue().try_pop(h)) {
        if (rec) rec->add(h);
        if (can) can->on_health(h);
        if (dds) dds->on_health(h);
        overruns = h.loop.overruns;
        ++nh;
      }
      const std::int64_t now = monotonic_ns();
      if (can) can->tick(now);
      if (dds) dds->tick(now);
      if (rec && (now - last_flush >= 1'000'000'000 || stopping)) {
        rec->flush_outputs();
        rec->flush_inputs();  // the bus receivers append, the player flushes its own too
        last_flush = now;
      }
      // Interval saves from the loop's snapshots (the final save is main's, after the stop).
      if (!o.state_path.empty() && !stopping &&
          static_cast<double>(now - last_save) * 1e-9 >= o.state_interval_s) {
        last_save = now;
        if (const rt::WearSnapshot* snap = loop.wear_snapshots().latest()) {
          std::string err;
          const bool ok =
              rt::save_wear_state(o.state_path, state_from(*snap, hash, nodes, cells), err);
          std::lock_guard<std::mutex> g(shared.m);
          if (ok) {
            ++shared.state_saves;
          } else {
            ++shared.state_save_failures;
          }
          if (!ok) complain("saving the wear state: %s", err.c_str());
        }
      }
      {
        std::lock_guard<std::mutex> g(shared.m);
        shared.telemetry += nt;
        shared.statuses += ns;
        shared.events += ne;
        if (have_level) shared.level = level;
        if (nh > 0) shared.overruns = overruns;
      }
      if (stopping) break;
      std::this_thread::sleep_for(period);
    }
  });

  if (can && inputs_from_can) can->start();
  std::atomic<std::uint64_t> played{0};
  std::thread in_thread;
  if (!log.entries.empty()) {
    const double length_s = static_cast<double>(log.end_ns()) * 1e-9;
    rt::shift_session_log(log, origin_ns);  // the session's time 0 = the daemon's start
    in_thread = std::thread([&] { play(log, loop.mailbox(), rec.get(), stop_io, played); });
    say("playing %zu input samples from %s (%.3f s)", log.entries.size(), o.input_log.c_str(),
        length_s);
  } else if (!inputs_from_can && !inputs_from_dds) {
    say("no input source: every required channel will go stale and the guard fails safe");
  }

  sd.notify("READY=1\nSTATUS=running");
  say("running: step %.0f us, %u ring nodes, %u bore cells", cfg.loop.step_period_s * 1e6, nodes,
      cells);

  // Main: signals, watchdog, status, duration.
  const std::int64_t start = monotonic_ns();
  const std::uint64_t wd_ns = sd.watchdog_usec() * 1000 / 2;
  std::int64_t last_ping = start, last_status = start;
  std::uint64_t last_cycles = 0;
  int exit_code = 0;
  const char* why = "end of --duration";
  for (;;) {
    timespec to{0, 100'000'000};
    siginfo_t info{};
    const int sig = sigtimedwait(&sigs, &info, &to);
    if (sig == SIGTERM || sig == SIGINT) {
      why = sig == SIGTERM ? "SIGTERM" : "SIGINT";
      break;
    }
    if (sig == SIGHUP) {
      if (o.config_path.empty()) {
        say("SIGHUP: running on the embedded configuration; nothing to re-read");
      } else {
        try {
          const models::EngineConfig again = config::load_engine_config(o.config_path);
          const bool same = config::config_hash(again) == hash;
          say("SIGHUP: %s is valid%s; nothing is applied while running (restart to apply)",
              o.config_path.c_str(),
              same ? " and its engine (artefact) part is unchanged"
                   : ", but its engine part changed: it needs a new artefact");
        } catch (const config::ConfigError& e) {
          complain("SIGHUP: %s is not valid now (the running configuration stays):\n%s",
                   o.config_path.c_str(), e.what());
        }
      }
    }
    const std::int64_t now = monotonic_ns();
    const std::uint64_t cycles = loop.cycles_done();
    if (wd_ns > 0 && cycles > last_cycles && static_cast<std::uint64_t>(now - last_ping) >= wd_ns) {
      sd.notify("WATCHDOG=1");  // only while the loop makes progress
      last_ping = now;
      last_cycles = cycles;
    }
    if (now - last_status >= 1'000'000'000) {
      last_status = now;
      std::lock_guard<std::mutex> g(shared.m);
      char b[200];
      std::snprintf(b, sizeof b, "STATUS=guard %s, %llu steps, %llu overruns, %llu state saves",
                    rt::guard_level_name(shared.level), static_cast<unsigned long long>(cycles),
                    static_cast<unsigned long long>(shared.overruns),
                    static_cast<unsigned long long>(shared.state_saves));
      sd.notify(b);
    }
    if (o.duration_s > 0.0 && static_cast<double>(now - start) * 1e-9 >= o.duration_s) break;
  }

  // Stop.
  const std::int64_t t_stop = monotonic_ns();
  sd.notify("STOPPING=1");
  say("stopping (%s)", why);
  stop_io.store(true, std::memory_order_release);
  if (in_thread.joinable()) in_thread.join();
  if (can) can->stop();
  stop_rt.store(true, std::memory_order_release);
  rt_thread.join();
  out_thread.join();
  if (dds) dds->close();
  // The final state from the stopped estimator itself.
  if (!o.state_path.empty()) {
    rt::WearSnapshot fin;
    fin.step = loop.cycles_done();
    fin.running_s = loop.running_s();
    const auto b = loop.estimator().ring().bore_wear_m();
    const auto r = loop.estimator().ring().ring_wear_m();
    fin.bore_wear_m.assign(b.begin(), b.end());
    fin.ring_wear_m.assign(r.begin(), r.end());
    std::string err;
    if (rt::save_wear_state(o.state_path, state_from(fin, hash, nodes, cells), err)) {
      ++shared.state_saves;
      say("wear state saved to %s (%.6f running hours)", o.state_path.c_str(),
          fin.running_s / 3600.0);
    } else {
      complain("saving the final wear state: %s", err.c_str());
      exit_code = 1;
    }
  }
  const double stop_s = static_cast<double>(monotonic_ns() - t_stop) * 1e-9;
  const rt::LoopCounters& lc = loop.stats().counters();
  const rt::GuardLevel final_level = loop.guard().level();
  if (rec) {
    rec->flush_outputs();
    char b[1600];
    std::snprintf(
        b, sizeof b,
        "{\n  \"configuration\": \"%s\",\n  \"config_hash\": \"%s\",\n  \"artefact\": \"%s\",\n"
        "  \"input\": \"%s\",\n  \"stopped_by\": \"%s\",\n  \"steps\": %llu,\n"
        "  \"overruns\": %llu,\n  \"skipped_periods\": %llu,\n  \"samples_played\": %llu,\n"
        "  \"telemetry_records\": %llu,\n  \"status_records\": %llu,\n  \"events\": %llu,\n"
        "  \"final_guard_level\": \"%s\",\n  \"running_hours\": %.9g,\n  \"state_saves\": %llu,\n"
        "  \"can_frames_accepted\": %llu,\n  \"can_frames_rejected\": %llu,\n"
        "  \"can_guard_frames_sent\": %llu,\n  \"can_telemetry_dropped\": %llu,\n"
        "  \"dds_inputs_received\": %llu,\n  \"dds_command_acks\": %llu,\n"
        "  \"state_save_failures\": %llu,\n"
        "  \"stop_seconds\": %.6f\n}\n",
        cfg_name.c_str(), hash.c_str(), o.artefact_path.c_str(), o.input_log.c_str(), why,
        static_cast<unsigned long long>(lc.steps), static_cast<unsigned long long>(lc.overruns),
        static_cast<unsigned long long>(lc.skipped_periods),
        static_cast<unsigned long long>(played.load()),
        static_cast<unsigned long long>(shared.telemetry),
        static_cast<unsigned long long>(shared.statuses),
        static_cast<unsigned long long>(shared.events), rt::guard_level_name(final_level),
        loop.running_s() / 3600.0, static_cast<unsigned long long>(shared.state_saves),
        static_cast<unsigned long long>(can ? can->counters().accepted : 0),
        static_cast<unsigned long long>(can ? can->counters().rejected : 0),
        static_cast<unsigned long long>(can ? can->outbox_counters().guard_sent : 0),
        static_cast<unsigned long long>(can ? can->outbox_counters().telemetry_dropped : 0),
        static_cast<unsigned long long>(dds ? dds->inputs_received() : 0),
        static_cast<unsigned long long>(dds ? dds->acks_sent() : 0),
        static_cast<unsigned long long>(shared.state_save_failures), stop_s);
    if (!rec->write_summary(b)) complain("cannot write session.json in %s", rec->folder().c_str());
  }
  loop.deactivate();
  say("stopped in %.3f s: %llu steps, %llu overruns, guard %s", stop_s,
      static_cast<unsigned long long>(lc.steps), static_cast<unsigned long long>(lc.overruns),
      rt::guard_level_name(final_level));
  return exit_code;
}

}  // namespace ringguard::daemon
