// Session logs and deterministic replay (session_log.hpp).
#include "ringguard/rt/session_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

namespace ringguard::rt {

namespace {

struct ChannelName {
  std::string_view name;
  SessionChannel channel;
};
constexpr ChannelName kNames[] = {
    {"crank", SessionChannel::kCrank},       {"speed", SessionChannel::kSpeed},
    {"pressure", SessionChannel::kPressure}, {"oil", SessionChannel::kOil},
    {"coolant", SessionChannel::kCoolant},   {"ir", SessionChannel::kIr},
    {"film", SessionChannel::kFilm},         {"command", SessionChannel::kCommand},
};

// A number as strtod reads it, the whole token (nan / inf included).
bool number(const std::string& tok, double& out) {
  if (tok.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size() && errno != ERANGE;
}

}  // namespace

const char* session_channel_name(SessionChannel c) noexcept {
  for (const auto& n : kNames) {
    if (n.channel == c) return n.name.data();
  }
  return "?";
}

SessionLogResult parse_session_log(const std::string& text, const std::string& name) {
  SessionLogResult r;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header = false;
  std::int64_t last_ns = 0;
  const auto bad = [&](const std::string& what) {
    r.ok = false;
    r.error = name + ":" + std::to_string(line_no) + ": " + what;
    r.log = SessionLog{};
    return r;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (!header) {
      if (tok.size() != 2 || tok[0] != "ringguard-session") {
        return bad("not a ringguard session log (the first line must be \"ringguard-session 1\")");
      }
      if (tok[1] != "1") return bad("session log version " + tok[1] + " (this reader reads 1)");
      header = true;
      continue;
    }
    double t_s = 0.0;
    if (tok.size() < 2 || !number(tok[0], t_s) || !std::isfinite(t_s) || t_s < 0.0 || t_s > 1e7) {
      return bad("expected \"<time_s> <channel> <values>\" with a time 0 … 1e7 s, got \"" + line +
                 "\"");
    }
    const std::int64_t t_ns = std::llround(t_s * 1e9);
    if (t_ns < last_ns) {
      return bad("time " + tok[0] + " s is before the previous line's (" +
                 std::to_string(static_cast<double>(last_ns) * 1e-9) +
                 " s): a session log is in time order");
    }
    last_ns = t_ns;
    const ChannelName* cn = nullptr;
    for (const auto& n : kNames) {
      if (tok[1] == n.name) cn = &n;
    }
    if (cn == nullptr) {
      return bad("unknown channel \"" + tok[1] +
                 "\" (crank, speed, pressure, oil, coolant, ir, film, command)");
    }
    const std::size_t nv = tok.size() - 2;
    std::vector<double> v(nv);
    if (cn->channel != SessionChannel::kCommand) {
      for (std::size_t k = 0; k < nv; ++k) {
        if (!number(tok[k + 2], v[k])) {
          return bad(tok[1] + ": \"" + tok[k + 2] + "\" is not a number");
        }
      }
    }
    SessionEntry e{t_ns, cn->channel, 0};
    auto& lg = r.log;
    switch (cn->channel) {
      case SessionChannel::kCrank:
        if (nv != 1) return bad("crank: one value (deg) expected, got " + std::to_string(nv));
        e.index = static_cast<std::uint32_t>(lg.crank.size());
        lg.crank.push_back({t_ns, v[0]});
        break;
      case SessionChannel::kSpeed:
      case SessionChannel::kOil:
      case SessionChannel::kCoolant:
      case SessionChannel::kFilm:
        if (nv != 1) return bad(tok[1] + ": one value expected, got " + std::to_string(nv));
        e.index = static_cast<std::uint32_t>(lg.scalar.size());
        lg.scalar.push_back({t_ns, v[0]});
        break;
      case SessionChannel::kPressure: {
        if (nv < 2 || nv % 2 != 0 || nv / 2 > kMaxPressureSamples) {
          return bad("pressure: 1 … " + std::to_string(kMaxPressureSamples) +
                     " (deg, Pa) pairs expected, got " + std::to_string(nv) + " values");
        }
        PressureBlock b;
        b.time_ns = t_ns;
        b.count = static_cast<std::uint32_t>(nv / 2);
        for (std::size_t k = 0; k < b.count; ++k) {
          b.crank_deg[k] = v[2 * k];
          b.pressure_Pa[k] = v[2 * k + 1];
        }
        e.index = static_cast<std::uint32_t>(lg.pressure.size());
        lg.pressure.push_back(b);
        break;
      }
      case SessionChannel::kIr: {
        if (nv < 1 || nv > kMaxIrZones) {
          return bad("ir: 1 … " + std::to_string(kMaxIrZones) +
                     " zone temperatures expected, got " + std::to_string(nv));
        }
        IrFrame f;
        f.time_ns = t_ns;
        f.count = static_cast<std::uint32_t>(nv);
        for (std::size_t k = 0; k < nv; ++k) f.zone_K[k] = v[k];
        e.index = static_cast<std::uint32_t>(lg.ir.size());
        lg.ir.push_back(f);
        break;
      }
      case SessionChannel::kCommand: {
        double seq = 0.0;
        if (nv != 2 || !number(tok[2], seq) || !(seq >= 1.0 && seq <= 4294967295.0) ||
            seq != std::floor(seq) || tok[3] != "reset") {
          return bad("command: \"<sequence ≥ 1> reset\" expected");
        }
        e.index = static_cast<std::uint32_t>(lg.command.size());
        lg.command.push_back({t_ns, static_cast<std::uint32_t>(seq), CommandCode::kResetGuard});
        break;
      }
    }
    lg.entries.push_back(e);
  }
  if (!header) {
    line_no = std::max(line_no, 1);
    return bad("empty: no \"ringguard-session 1\" line");
  }
  r.ok = true;
  return r;
}

SessionLogResult read_session_log(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    SessionLogResult r;
    r.error = path + ": cannot open (" + std::strerror(errno) + ")";
    return r;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_session_log(ss.str(), path);
}

namespace {
void append_number(std::string& out, double v) {
  char b[32];
  if (std::isnan(v)) {
    out += " nan";
  } else if (std::isinf(v)) {
    out += v > 0.0 ? " inf" : " -inf";
  } else {
    std::snprintf(b, sizeof b, " %.17g", v);
    out += b;
  }
}
void append_time(std::string& out, std::int64_t origin_ns, std::int64_t t_ns) {
  char b[32];
  const std::int64_t d = std::max<std::int64_t>(t_ns - origin_ns, 0);
  // Whole nanoseconds as seconds with nine decimals: exact back to the nanosecond.
  std::snprintf(b, sizeof b, "%lld.%09lld", static_cast<long long>(d / 1000000000),
                static_cast<long long>(d % 1000000000));
  out += b;
}
}  // namespace

std::string session_log_header() { return "ringguard-session 1\n"; }

void append_session_line(std::string& out, std::int64_t origin_ns, const EncoderSample& s) {
  append_time(out, origin_ns, s.time_ns);
  out += " crank";
  append_number(out, s.angle_deg);
  out += '\n';
}

void append_session_line(std::string& out, std::int64_t origin_ns, SessionChannel channel,
                         const ScalarSample& s) {
  append_time(out, origin_ns, s.time_ns);
  out += ' ';
  out += session_channel_name(channel);
  append_number(out, s.value);
  out += '\n';
}

void append_session_line(std::string& out, std::int64_t origin_ns, const PressureBlock& s) {
  append_time(out, origin_ns, s.time_ns);
  out += " pressure";
  const std::size_t n = std::min<std::size_t>(s.count, kMaxPressureSamples);
  for (std::size_t k = 0; k < n; ++k) {
    append_number(out, s.crank_deg[k]);
    append_number(out, s.pressure_Pa[k]);
  }
  out += '\n';
}

void append_session_line(std::string& out, std::int64_t origin_ns, const IrFrame& s) {
  append_time(out, origin_ns, s.time_ns);
  out += " ir";
  const std::size_t n = std::min<std::size_t>(s.count, kMaxIrZones);
  for (std::size_t k = 0; k < n; ++k) append_number(out, s.zone_K[k]);
  out += '\n';
}

void append_session_line(std::string& out, std::int64_t origin_ns, const OperatorCommand& s) {
  if (s.code != CommandCode::kResetGuard) {
    out += "# command " + std::to_string(s.sequence) + " (not a reset) at ";
    append_time(out, origin_ns, s.time_ns);
    out += '\n';
    return;
  }
  append_time(out, origin_ns, s.time_ns);
  out += " command " + std::to_string(s.sequence) + " reset\n";
}

void append_session_line(std::string& out, std::int64_t origin_ns, const SessionLog& log,
                         const SessionEntry& e) {
  switch (e.channel) {
    case SessionChannel::kCrank:
      append_session_line(out, origin_ns, log.crank[e.index]);
      break;
    case SessionChannel::kSpeed:
    case SessionChannel::kOil:
    case SessionChannel::kCoolant:
    case SessionChannel::kFilm:
      append_session_line(out, origin_ns, e.channel, log.scalar[e.index]);
      break;
    case SessionChannel::kPressure:
      append_session_line(out, origin_ns, log.pressure[e.index]);
      break;
    case SessionChannel::kIr:
      append_session_line(out, origin_ns, log.ir[e.index]);
      break;
    case SessionChannel::kCommand:
      append_session_line(out, origin_ns, log.command[e.index]);
      break;
  }
}

void shift_session_log(SessionLog& log, std::int64_t offset_ns) noexcept {
  for (SessionEntry& e : log.entries) e.time_ns += offset_ns;
  for (EncoderSample& s : log.crank) s.time_ns += offset_ns;
  for (ScalarSample& s : log.scalar) s.time_ns += offset_ns;
  for (PressureBlock& s : log.pressure) s.time_ns += offset_ns;
  for (IrFrame& s : log.ir) s.time_ns += offset_ns;
  for (OperatorCommand& s : log.command) s.time_ns += offset_ns;
}

void publish(const SessionLog& log, const SessionEntry& e, InputMailbox& mb) noexcept {
  switch (e.channel) {
    case SessionChannel::kCrank:
      mb.publish_encoder(log.crank[e.index]);
      break;
    case SessionChannel::kSpeed:
      mb.publish_speed(log.scalar[e.index]);
      break;
    case SessionChannel::kPressure:
      mb.publish_cylinder_pressure(log.pressure[e.index]);
      break;
    case SessionChannel::kOil:
      mb.publish_oil_temperature(log.scalar[e.index]);
      break;
    case SessionChannel::kCoolant:
      mb.publish_coolant_temperature(log.scalar[e.index]);
      break;
    case SessionChannel::kIr:
      mb.publish_ir(log.ir[e.index]);
      break;
    case SessionChannel::kFilm:
      mb.publish_supplied_film(log.scalar[e.index]);
      break;
    case SessionChannel::kCommand:
      mb.publish_command(log.command[e.index]);
      break;
  }
}

ReplayResult replay_session(Loop& loop, SimulatedClock& clock, const SessionLog& log,
                            double duration_s, const ReplaySinks& sinks) {
  ReplayResult r;
  if (loop.state() != LoopState::kConfigured) {
    r.error = std::string("replay: the loop is ") + loop_state_name(loop.state()) +
              (loop.error().empty() ? "" : ": " + loop.error()) + " (configure it first)";
    return r;
  }
  if (!loop.activate()) {
    r.error = "replay: activate failed: " + loop.error();
    return r;
  }
  const std::int64_t period = loop.period_ns();
  const std::int64_t end_ns =
      duration_s > 0.0 ? clock.now_ns() + std::llround(duration_s * 1e9) : log.end_ns() + period;
  const std::uint64_t total =
      static_cast<std::uint64_t>(std::max<std::int64_t>(0, (end_ns - clock.now_ns()) / period));
  std::size_t next = 0;
  Telemetry tel;
  GuardStatus st;
  HealthRecord hr;
  GuardEvent ev;
  while (loop.next_deadline_ns() <= end_ns) {
    const std::int64_t deadline = loop.next_deadline_ns();
    while (next < log.entries.size() && log.entries[next].time_ns <= deadline) {
      publish(log, log.entries[next], loop.mailbox());
      ++next;
      ++r.samples_published;
    }
    loop.cycle();
    ++r.steps;
    while (loop.telemetry_queue().try_pop(tel)) {
      if (sinks.telemetry) sinks.telemetry(tel);
    }
    while (loop.status_queue().try_pop(st)) {
      if (sinks.status) sinks.status(st);
    }
    while (loop.health_queue().try_pop(hr)) {
      if (sinks.health) sinks.health(hr);
    }
    while (loop.event_queue().try_pop(ev)) {
      if (sinks.event) sinks.event(ev);
    }
    if (sinks.progress && sinks.progress_every_steps > 0 &&
        r.steps % sinks.progress_every_steps == 0) {
      sinks.progress(r.steps, total);
    }
  }
  loop.deactivate();
  r.ok = true;
  return r;
}

}  // namespace ringguard::rt
