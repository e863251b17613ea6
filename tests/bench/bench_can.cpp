// ringguard_bench_can — CAN codec and SocketCAN send figures (a plain program, never a test).
//
//   ringguard_bench_can [IFACE [FRAMES]]
//
// Prints ns per encode / decode of each ringguard message (and frames/s), ns per candump line
// format / parse; with IFACE (e.g. vcan0 inside the CAN microVM: tests/hil/run-in-vm -- …)
// also encode + SocketCan::send of FRAMES frames (default 200000) as fast as the socket takes
// them: frames/s sent, and how often the send was refused (ENOBUFS / EAGAIN → retried).
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "ringguard/bus/can_codec.hpp"
#include "ringguard/bus/candump_log.hpp"
#include "ringguard/bus/socketcan.hpp"

namespace {

using namespace ringguard::bus;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

volatile std::uint8_t g_sink = 0;  // keeps the optimiser from dropping the work

template <class Msg>
void bench_message(const char* name, Msg m, int n) {
  CanFrame f;
  std::int64_t t0 = now_ns();
  for (int i = 0; i < n; ++i) {
    m.counter = static_cast<std::uint8_t>(i & 15);
    (void)encode(m, f);
    g_sink = static_cast<std::uint8_t>(g_sink ^ f.data[7]);
  }
  const double enc = static_cast<double>(now_ns() - t0) / n;
  Msg out;
  (void)encode(m, f);
  t0 = now_ns();
  for (int i = 0; i < n; ++i) {
    (void)decode(f, out);
    g_sink = static_cast<std::uint8_t>(g_sink ^ out.counter);
  }
  const double dec = static_cast<double>(now_ns() - t0) / n;
  std::printf("%-20s encode %6.1f ns (%5.1f Mframes/s)  decode %6.1f ns\n", name, enc, 1e3 / enc,
              dec);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = 2'000'000;
  std::printf("CAN codec, %d iterations each (single thread)\n", n);
  GuardStateMsg g;
  g.overall = CanLevel::kWarn;
  g.level[3] = CanLevel::kWarn;
  g.worst_quantity = 3;
  bench_message("RG_GuardState", g, n);
  HeartbeatMsg hb;
  hb.loop_state = CanLoopState::kActive;
  hb.latency_p99_s = 21e-6;
  hb.compute_p99_s = 8e-6;
  bench_message("RG_Heartbeat", hb, n);
  FilmSummaryMsg fs;
  fs.regime = 3;
  fs.film_ratio_node = 24;
  fs.film_ratio_min = 1.3;
  fs.film_min_m = 0.4e-6;
  fs.asperity_share = 0.1;
  fs.friction_power_W = 40.0;
  bench_message("RG_FilmSummary", fs, n);
  SapphireThermalMsg st;
  st.thermal_status = 0;
  st.surface_temperature_max_K = 330.0;
  st.through_wall_delta_K = 10.0;
  st.stress_ratio = 0.1;
  bench_message("RG_SapphireThermal", st, n);
  EngineStateMsg es;
  es.crank_deg = 123.4;
  es.speed_rpm = 1500.0;
  bench_message("TC_EngineState", es, n);
  TemperaturesMsg tt;
  tt.group = TemperatureGroup::kIrZones;
  tt.first_index = 9;
  tt.zone_K = {340.0, 341.0, 342.0};
  bench_message("TC_Temperatures", tt, n);

  {
    LogRecord r;
    r.time_ns = 1'700'000'000'123'456'000LL;
    r.set_interface("vcan0");
    (void)encode(g, r.frame);
    std::array<char, kMaxLogLine> buf{};
    std::int64_t t0 = now_ns();
    std::size_t len = 0;
    for (int i = 0; i < n / 4; ++i) len = format_candump_line(r, buf);
    const double fmt = static_cast<double>(now_ns() - t0) / (n / 4);
    const std::string_view line(buf.data(), len);
    LogRecord back;
    t0 = now_ns();
    for (int i = 0; i < n / 4; ++i) (void)parse_candump_line(line, back);
    const double parse = static_cast<double>(now_ns() - t0) / (n / 4);
    std::printf("candump line        format %6.1f ns  parse %6.1f ns\n", fmt, parse);
  }

  if (argc < 2) return 0;
  const int frames = argc > 2 ? std::atoi(argv[2]) : 200'000;
  SocketCan s;
  SocketCanOptions o;
  o.interface = argv[1];
  o.error_mask = 0;
  if (const SocketCanError e = s.open(o); e != SocketCanError::kOk) {
    std::fprintf(stderr, "open %s: %s (errno %d)\n", argv[1], socketcan_error_name(e),
                 s.last_errno());
    return 1;
  }
  FilmSummaryMsg m = fs;
  CanFrame f;
  std::uint64_t refused = 0, failed = 0;
  const std::int64_t t0 = now_ns();
  for (int i = 0; i < frames; ++i) {
    m.counter = static_cast<std::uint8_t>(i & 15);
    (void)encode(m, f);
    TxStatus st2 = s.send(f);
    while (is_queue_full(st2)) {  // the bench wants every frame out: retry, count
      ++refused;
      st2 = s.send(f);
    }
    if (st2 != TxStatus::kOk) ++failed;
  }
  const double dt = static_cast<double>(now_ns() - t0) * 1e-9;
  std::printf(
      "SocketCAN %s: %d frames encode+send in %.3f s: %.0f frames/s, %.2f us/frame; "
      "%llu refused (ENOBUFS/EAGAIN, retried), %llu failed\n",
      argv[1], frames, dt, frames / dt, dt * 1e6 / frames, static_cast<unsigned long long>(refused),
      static_cast<unsigned long long>(failed));
  return failed == 0 ? 0 : 1;
}
