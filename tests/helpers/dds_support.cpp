// Test support for the DDS bus (dds_support.hpp).
#include "dds_support.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace ringguard::test::dds {

RingFilm ring_film(std::uint64_t seq) {
  RingFilm m;
  m.node_count = static_cast<std::uint16_t>(kRingNodes);
  m.sequence_number = seq;
  m.time_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  m.crank_angle_deg = std::fmod(static_cast<double>(seq) * 7.5, 720.0);
  m.speed_rpm = 1200.0 + static_cast<double>(seq);
  for (std::size_t i = 0; i < kRingNodes; ++i) {
    m.h_min_m[i] = 1e-6 * (1.0 + 0.01 * static_cast<double>(i) + 1e-3 * static_cast<double>(seq));
    m.regime[i] = static_cast<std::uint8_t>(1 + (i + seq) % 5);
  }
  m.film_ratio_min = 2.5 + 1e-3 * static_cast<double>(seq);
  m.film_ratio_node = static_cast<std::uint16_t>(seq % kRingNodes);
  m.estimate_status = static_cast<std::uint8_t>(seq % 3);
  m.guard_level = static_cast<GuardLevel>(seq % 4);
  return m;
}

WearState wear_state(std::uint64_t seq) {
  WearState m;
  m.wear_rate_node = static_cast<std::uint16_t>(seq % kRingNodes);
  m.sequence_number = seq;
  m.time_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  m.wear_rate_max_m_per_s = 1e-12 * static_cast<double>(seq);
  m.bore_wear_max_m = 1e-9 * static_cast<double>(seq);
  m.asperity_share = 0.01 * static_cast<double>(seq % 100);
  m.friction_power_W = 150.0 + static_cast<double>(seq);
  return m;
}

SapphireRisk sapphire_risk(std::uint64_t seq) {
  SapphireRisk m;
  m.thermal_status = static_cast<std::uint8_t>(seq % 7);
  m.sequence_number = seq;
  m.time_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  m.risk_index = 0.25 + 1e-3 * static_cast<double>(seq);
  m.criterion = static_cast<RiskCriterion>(seq % 5);
  m.risk_node = static_cast<std::int32_t>(seq % 1000) - 1;
  m.surface_temperature_max_K = 400.0 + static_cast<double>(seq);
  m.through_wall_delta_K = 20.0 + 0.5 * static_cast<double>(seq);
  m.stress_ratio = 0.3;
  m.heating_rate_K_per_s = 2.0 + static_cast<double>(seq);
  m.ir_corrections = seq / 10;
  return m;
}

LoopStatistics loop_statistics(std::uint64_t seq) {
  LoopStatistics m;
  m.escalated = seq % 2 == 1;
  m.sequence_number = seq;
  m.time_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  m.steps = seq * 100;
  m.overruns = seq;
  m.skipped_periods = seq / 2;
  m.escalations = seq / 3;
  m.latency_p50_ns = 5000;
  m.latency_p99_ns = 20000 + static_cast<std::int64_t>(seq);
  m.latency_max_ns = 80000;
  m.compute_p50_ns = 9000;
  m.compute_p99_ns = 15000;
  m.compute_max_ns = 30000 + static_cast<std::int64_t>(seq);
  m.telemetry_dropped = seq + 1;
  m.status_dropped = seq + 2;
  m.health_dropped = seq + 3;
  m.events_dropped = seq + 4;
  m.inputs_rejected = seq + 5;
  m.commands_missed = seq + 6;
  return m;
}

Heartbeat heartbeat(std::uint64_t seq) {
  Heartbeat m;
  m.loop_state = 2;  // rt::LoopState::kActive
  m.overall_level = static_cast<GuardLevel>(seq % 4);
  m.sequence_number = seq;
  m.time_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  return m;
}

EngineState engine_state(std::uint64_t seq) {
  EngineState m;
  m.pressure_count = static_cast<std::uint16_t>(seq % (kPressurePairsMax + 1));
  m.sequence_number = seq;
  m.time_ns = static_cast<std::int64_t>(seq) * 1'000'000;
  m.crank_angle_deg = std::fmod(static_cast<double>(seq) * 3.0, 720.0);
  m.speed_rpm = 1500.0;
  m.oil_temperature_K = 360.0 + 0.1 * static_cast<double>(seq);
  m.coolant_temperature_K = 350.0;
  for (std::size_t i = 0; i < m.pressure_count; ++i) {
    m.pressure_crank_deg[i] = m.crank_angle_deg - 0.5 * static_cast<double>(i);
    m.cylinder_pressure_Pa[i] = 1e5 * (1.0 + static_cast<double>(i + seq % 10));
  }
  return m;
}

GuardStatus guard_status(GuardQuantity q, std::uint32_t round) {
  GuardStatus m;
  const auto qi = static_cast<std::uint32_t>(q);
  m.quantity = q;
  m.latched = (qi + round) % 3 == 0;
  m.channel_status = qi >= 7 && qi < 14 ? static_cast<std::uint8_t>(round % 11) : 0;
  m.sequence_number = 1000 * round + qi;
  m.time_ns = static_cast<std::int64_t>(round) * 1'000'000'000;
  m.crank_angle_deg = 10.0 * round;
  m.level = static_cast<GuardLevel>((qi + round) % 4);
  m.overall_level = GuardLevel::kShutdown;
  m.reason = static_cast<GuardReason>((qi + round) % 10);
  m.value = 0.5 * qi + 100.0 * round;
  m.last_command_sequence = round;
  return m;
}

Command command(std::uint32_t sender, std::uint32_t seq) {
  Command c;
  c.sender_id = sender;
  c.sequence_number = seq;
  c.time_ns = static_cast<std::int64_t>(seq) * 1000;
  c.code = CommandCode::kResetGuard;
  return c;
}

CommandAck answer(const Command& c) {
  CommandAck a;
  a.sender_id = c.sender_id;
  a.sequence_number = c.sequence_number;
  a.time_ns = c.time_ns + 1;
  a.code = c.code;
  const bool odd = c.sequence_number % 2 == 1;
  a.status = odd ? AckStatus::kAccepted : AckStatus::kRefused;
  a.reason = odd ? AckReason::kNone : AckReason::kCausePersists;
  return a;
}

std::uint32_t unique_engine_id() {
  static std::atomic<std::uint32_t> counter{0};
  const auto t = static_cast<std::uint32_t>(
      std::chrono::steady_clock::now().time_since_epoch().count() & 0xFFFF);
  const auto pid = static_cast<std::uint32_t>(::getpid());
  const std::uint32_t id = ((pid & 0x3FFF) << 16) ^ (t << 2) ^ counter.fetch_add(1);
  return id == 0 ? 1 : id;
}

std::string unique_partition() {
  return "ringguard_test_" + std::to_string(::getpid()) + "_" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
}

// ---- Recorder ---------------------------------------------------------------------------

void Recorder::on_command(const Command& m) noexcept {
  Bus* responder = nullptr;
  {
    std::lock_guard<std::mutex> lock(mu_);
    commands_.push_back(m);
    responder = responder_;
  }
  if (responder != nullptr) (void)responder->publish(answer(m));
  cv_.notify_all();
}

std::size_t Recorder::count_events(BusEventKind k, Topic t) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::size_t n = 0;
  for (const BusEvent& e : events_) n += (e.kind == k && e.topic == t) ? 1 : 0;
  return n;
}

bool Recorder::wait_until(const std::function<bool()>& pred,
                          std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::chrono::milliseconds(10));
  }
}

bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// ---- ChildProcess -----------------------------------------------------------------------

ChildProcess::ChildProcess(const std::vector<std::string>& argv) {
  int in_pipe[2];
  int out_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0 || ::pipe2(out_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in_pipe[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], STDOUT_FILENO);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = ::posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  in_fd_ = in_pipe[1];
  out_fd_ = out_pipe[0];
  if (rc != 0) {
    ::close(in_fd_);
    ::close(out_fd_);
    throw std::runtime_error("posix_spawn " + argv[0] + ": " + std::strerror(rc));
  }
  ::signal(SIGPIPE, SIG_IGN);  // a child that died must not kill the test on write
}

ChildProcess::~ChildProcess() {
  close_stdin();
  if (!wait_exit(std::chrono::seconds(10))) {
    ::kill(pid_, SIGKILL);  // our own child, by its pid
    int st = 0;
    (void)::waitpid(pid_, &st, 0);
  }
  if (out_fd_ >= 0) ::close(out_fd_);
}

std::optional<std::string> ChildProcess::read_line(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{out_fd_, POLLIN, 0};
    const int n = ::poll(&p, 1, static_cast<int>(left.count()));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    char buf[512];
    const ssize_t got = ::read(out_fd_, buf, sizeof buf);
    if (got <= 0) return std::nullopt;  // EOF: the child closed stdout or exited
    buffer_.append(buf, static_cast<std::size_t>(got));
  }
}

bool ChildProcess::expect_line(const std::string& line, std::chrono::milliseconds timeout,
                               std::vector<std::string>* seen) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    auto got = read_line(left);
    if (!got) return false;
    if (seen != nullptr) seen->push_back(*got);
    if (*got == line) return true;
  }
}

void ChildProcess::write_line(const std::string& line) {
  if (in_fd_ < 0) return;
  const std::string s = line + "\n";
  (void)!::write(in_fd_, s.data(), s.size());
}

void ChildProcess::close_stdin() {
  if (in_fd_ >= 0) {
    ::close(in_fd_);
    in_fd_ = -1;
  }
}

std::optional<int> ChildProcess::wait_exit(std::chrono::milliseconds timeout) {
  if (exited_) return status_;
  close_stdin();
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      exited_ = true;
      status_ = st;
      return st;
    }
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace ringguard::test::dds
