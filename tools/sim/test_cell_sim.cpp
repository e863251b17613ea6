#include "test_cell_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

#include "ringguard/bus/can_codec.hpp"
#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_fe.hpp"
#include "ringguard/offline/thermal_loads.hpp"
#include "ringguard/rt/inputs.hpp"
#include "ringguard/rt/session_log.hpp"

namespace ringguard::sim {

namespace {

constexpr double kPsi_Pa = 6894.757;
constexpr double kAtm_Pa = 101325.0;
constexpr double kNominalFilm_m = 0.3e-6;   // LIF reading of a well-oiled liner (PHYSICS.md)
constexpr double kStarvedFilm_m = 0.02e-6;  // what is left after the supply collapses
constexpr double kHotOil_K = 353.15;
constexpr double kCoolant_K = 343.15;
constexpr double kStarvation_s = 1.5;  // how long the starvation scenario's supply is gone

constexpr ScenarioInfo kScenarios[] = {
    {"warmup", "500 rpm for 2 s, ramp to 1500 rpm at 17 s, 2 PSI boost, oil 45 -> 80 C", 20.0,
     -1.0},
    {"boost8", "1500 rpm at 8 PSI boost", 10.0, -1.0},
    {"starvation", "1500 rpm, 2 PSI; supplied film 0.3 -> 0.02 um at the event, back 1.5 s later",
     6.0, 2.5},
    {"hotspot", "1500 rpm, 2 PSI, IR camera; a hot spot on the bore from the event (3-D FE)", 20.0,
     5.0},
    {"dropout", "the oil temperature sensor stops sending at the event", 6.0, 2.0},
    {"frozen", "speed ramp 1500 -> 1000 rpm from 1 s; the speed sensor freezes at the event", 8.0,
     2.0},
    {"nan", "the oil temperature reads NaN from the event", 6.0, 3.0},
    {"range", "the oil temperature reads 200 C (range -20 ... 180 C) from the event", 6.0, 3.0},
    {"slip", "the encoder coupling slips from the event: it reads 8 % slow", 6.0, 3.0},
    {"bus-lost", "10 % of the frames lost for 1 s from the event, then 30 ms of silence", 6.0, 2.0},
    {"bus-late", "5 % of the frames 1.5 ms late (overtaken by the next) from the event", 6.0, 2.0},
    {"bus-duplicate", "5 % of the frames arrive twice from the event", 6.0, 2.0},
};

const ScenarioInfo* find_scenario(const std::string& name) {
  for (const ScenarioInfo& s : kScenarios) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

void check_rate(double v, double lo, double hi, const char* name, bool zero_ok) {
  if (!std::isfinite(v) || (!(zero_ok && v == 0.0) && (v < lo || v > hi))) {
    char b[200];
    std::snprintf(b, sizeof b, "sim: %s = %g outside %s%g … %g", name, v, zero_ok ? "0 or " : "",
                  lo, hi);
    throw std::invalid_argument(b);
  }
}

// Speed profile of a scenario (rpm) and its exact integral (crank degrees since t = 0).
struct SpeedProfile {
  // Piecewise linear through (t, rpm); constant beyond the ends.
  std::vector<double> t, n;
  [[nodiscard]] double at(double s) const {
    if (s <= t.front()) return n.front();
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (s <= t[k]) return n[k - 1] + (n[k] - n[k - 1]) * (s - t[k - 1]) / (t[k] - t[k - 1]);
    }
    return n.back();
  }
  // ∫₀ˢ 6 n dt (deg): trapezoids between the knots, exact for the piecewise-linear n.
  [[nodiscard]] double angle(double s) const {
    double a = 0.0, prev_t = 0.0, prev_n = at(0.0);
    for (const double k : t) {
      if (k <= 0.0) continue;
      if (k >= s) break;
      const double nk = at(k);
      a += 3.0 * (prev_n + nk) * (k - prev_t);
      prev_t = k;
      prev_n = nk;
    }
    return a + 3.0 * (prev_n + at(s)) * (s - prev_t);
  }
};

double wrap720(double deg) {
  double w = std::fmod(deg, 720.0);
  if (w < 0.0) w += 720.0;
  return w >= 720.0 ? 0.0 : w;
}

// The IR camera's truth: the full nonlinear FE of the sapphire wall (thermal_fe.hpp) from the
// gas-side steady state, a hot-spot flux on one camera zone from event_s on, read as the
// tributary-weighted mean of each zone's bore nodes (trapezoid weights along z).
struct CameraTruth {
  std::vector<double> times_s;
  std::vector<std::vector<double>> zones_K;  // per time
  int hot_zone{-1};
};

CameraTruth camera_truth(const models::EngineConfig& cfg, double duration_s, double event_s,
                         double flux_W_per_m2, const SimOptions& o) {
  const auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };
  const models::SapphireConfig& sc = cfg.sapphire;
  say("hotspot: gas side of the cycle");
  const offline::GasSideCycle gas = offline::gas_side_cycle(cfg);
  const offline::SapphireModelSetup setup = offline::sapphire_model_setup(cfg, gas);
  offline::ThermalSolverOptions fe_opt;
  fe_opt.picard_tolerance_K = 1e-6;
  offline::CylinderThermalFe fe(setup.geometry, offline::sapphire_material(), setup.bcs, fe_opt);
  const offline::CylinderGeometry& g = setup.geometry;
  say("hotspot: FE steady state of the gas side (" + std::to_string(fe.node_count()) + " nodes)");
  offline::ThermalSolveReport rep;
  Eigen::VectorXd temps = fe.solve_steady(Eigen::VectorXd::Constant(fe.node_count(), 340.0), &rep);
  if (!rep.converged) throw std::runtime_error("sim: FE steady state did not converge");

  // Camera zones: column by θ, row by z over the whole length, zone = row · around + column.
  const int around = sc.ir_zones_around, axial = sc.ir_zones_axial;
  const int zones = around * axial;
  std::vector<std::vector<std::pair<int, double>>> zone_nodes(static_cast<std::size_t>(zones));
  std::vector<int> zone_of_bore(static_cast<std::size_t>(g.n_theta) * (g.n_z + 1), -1);
  for (int j = 0; j <= g.n_z; ++j) {
    const double z = fe.node_z_m(j);
    const int row = std::min(axial - 1, static_cast<int>(z / g.length_m * axial));
    const double w = (j == 0 || j == g.n_z) ? 0.5 : 1.0;
    for (int i = 0; i < g.n_theta; ++i) {
      const double th = fe.node_theta_rad(i);
      const int col =
          std::min(around - 1, static_cast<int>(th / (2.0 * std::numbers::pi) * around));
      const int zone = row * around + col;
      zone_nodes[static_cast<std::size_t>(zone)].emplace_back(fe.node_index(i, j, 0), w);
      zone_of_bore[static_cast<std::size_t>(j) * g.n_theta + i] = zone;
    }
  }
  for (int c = 0; c < zones; ++c) {
    if (zone_nodes[static_cast<std::size_t>(c)].empty()) {
      throw std::invalid_argument("sim: camera zone " + std::to_string(c) +
                                  " has no FE bore node (mesh too coarse for the camera)");
    }
  }
  const auto read = [&](const Eigen::VectorXd& t) {
    std::vector<double> out(static_cast<std::size_t>(zones));
    for (int c = 0; c < zones; ++c) {
      double s = 0.0, w = 0.0;
      for (const auto& [node, wt] : zone_nodes[static_cast<std::size_t>(c)]) {
        s += wt * t[node];
        w += wt;
      }
      out[static_cast<std::size_t>(c)] = s / w;
    }
    return out;
  };
  // The hot spot: the thrust-side zone of the row holding the ring's top edge at TDC, where
  // a scuffing ring heats the wall first.
  CameraTruth truth;
  const double z_tdc =
      cfg.geometry.top_ring_tdc_z_m - sc.top_end_z_m + 0.5 * cfg.ring.axial_width_m;
  const int hot_row = std::clamp(static_cast<int>(z_tdc / g.length_m * axial), 0, axial - 1);
  truth.hot_zone = hot_row * around;
  offline::ThermalBcs hot = setup.bcs;
  if (hot.inner.flux_node_W_per_m2.empty()) {
    hot.inner.flux_node_W_per_m2.assign(zone_of_bore.size(), 0.0);
  }
  for (std::size_t k = 0; k < zone_of_bore.size(); ++k) {
    if (zone_of_bore[k] == truth.hot_zone) hot.inner.flux_node_W_per_m2[k] += flux_W_per_m2;
  }
  // Backward Euler at a quarter of the configured thermal step (≤ 0.25 s): the camera samples
  // are interpolated linearly between FE steps.
  const double dt = std::min(0.25, 0.25 * cfg.sapphire.thermal_time_step_s);
  const int steps = static_cast<int>(std::ceil(duration_s / dt));
  truth.times_s.push_back(0.0);
  truth.zones_K.push_back(read(temps));
  bool heated = false;
  for (int k = 1; k <= steps; ++k) {
    const double t_end = k * dt;
    if (!heated && t_end > event_s) {
      fe.set_bcs(hot);
      heated = true;
    }
    temps = fe.step(temps, dt);
    truth.times_s.push_back(t_end);
    truth.zones_K.push_back(read(temps));
    if (k % 8 == 0) say("hotspot: FE " + std::to_string(k) + "/" + std::to_string(steps));
  }
  return truth;
}

std::vector<double> interpolate(const CameraTruth& c, double t) {
  const auto it = std::upper_bound(c.times_s.begin(), c.times_s.end(), t);
  if (it == c.times_s.begin()) return c.zones_K.front();
  if (it == c.times_s.end()) return c.zones_K.back();
  const std::size_t k = static_cast<std::size_t>(it - c.times_s.begin());
  const double w = (t - c.times_s[k - 1]) / (c.times_s[k] - c.times_s[k - 1]);
  std::vector<double> out(c.zones_K[k].size());
  for (std::size_t z = 0; z < out.size(); ++z) {
    out[z] = c.zones_K[k - 1][z] + w * (c.zones_K[k][z] - c.zones_K[k - 1][z]);
  }
  return out;
}

// The fate of one transmitted frame under the faults: how often it arrives and how late.
struct Fate {
  int copies{1};
  double late_s{0.0};
};

class FaultDraw {
 public:
  explicit FaultDraw(const BusFaults& f) : f_(f), rng_(f.seed) {}
  Fate next(double t) {
    Fate fate;
    const double u = uni_(rng_);  // one draw per frame, whatever the window: reproducible
    if (f_.outage_from_s >= 0.0 && t >= f_.outage_from_s && t < f_.outage_to_s) {
      fate.copies = 0;
      return fate;
    }
    if (f_.from_s < 0.0 || t < f_.from_s || t >= f_.to_s) return fate;
    double p = u;
    if (p < f_.lost_probability) {
      fate.copies = 0;
      return fate;
    }
    p -= f_.lost_probability;
    if (p < f_.late_probability) {
      fate.late_s = f_.late_s;
      return fate;
    }
    p -= f_.late_probability;
    if (p < f_.duplicate_probability) fate.copies = 2;
    return fate;
  }

 private:
  BusFaults f_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
};

void tally(WriteCounts& c, const Fate& f) {
  ++c.frames;
  if (f.copies == 0) ++c.lost;
  if (f.copies == 2) ++c.duplicated;
  if (f.late_s > 0.0 && f.copies > 0) ++c.late;
}

}  // namespace

std::span<const ScenarioInfo> scenarios() noexcept { return kScenarios; }

SimSession simulate(const models::EngineConfig& cfg_in, const SimOptions& o) {
  const ScenarioInfo* info = find_scenario(o.scenario);
  if (info == nullptr) {
    std::string names;
    for (const ScenarioInfo& s : kScenarios)
      names += std::string(names.empty() ? "" : ", ") + s.name;
    throw std::invalid_argument("sim: unknown scenario '" + o.scenario + "' (one of " + names +
                                ")");
  }
  SimSession s;
  s.scenario = info->name;
  s.description = info->summary;
  s.duration_s = o.duration_s > 0.0 ? o.duration_s : info->duration_s;
  check_rate(s.duration_s, 0.1, 3600.0, "duration_s", false);
  s.event_s = info->event_s < 0.0 ? -1.0 : (o.event_s >= 0.0 ? o.event_s : info->event_s);
  if (s.event_s >= s.duration_s) {
    throw std::invalid_argument("sim: the event at " + std::to_string(s.event_s) +
                                " s is not inside the " + std::to_string(s.duration_s) +
                                " s session");
  }
  check_rate(o.encoder_rate_hz, 10.0, 10000.0, "encoder_rate_hz", false);
  check_rate(o.pressure_rate_hz, 1.0, 10000.0, "pressure_rate_hz", true);
  check_rate(o.fluids_rate_hz, 1.0, 1000.0, "fluids_rate_hz", false);
  check_rate(o.speed_rate_hz, 1.0, 10000.0, "speed_rate_hz", false);
  check_rate(o.film_rate_hz, 1.0, 1000.0, "film_rate_hz", true);
  check_rate(o.camera_rate_hz, 1.0, 100.0, "camera_rate_hz", false);
  check_rate(o.start_crank_deg, 0.0, 720.0, "start_crank_deg", false);
  check_rate(o.hotspot_W_per_m2, 1.0, 1e8, "hotspot_W_per_m2", false);
  check_rate(o.outage_s, 1e-3, 10.0, "outage_s", false);
  const std::string sc = s.scenario;
  const double ev = s.event_s, dur = s.duration_s;

  // Operating profile.
  SpeedProfile speed{{0.0}, {1500.0}};
  double boost_psi = 2.0;
  if (sc == "warmup") speed = {{0.0, 2.0, 17.0}, {500.0, 500.0, 1500.0}};
  if (sc == "frozen") speed = {{0.0, 1.0, 7.0}, {1500.0, 1500.0, 1000.0}};
  if (sc == "boost8") boost_psi = 8.0;
  models::EngineConfig cfg = cfg_in;
  cfg.operating.intake_pressure_Pa = kAtm_Pa + boost_psi * kPsi_Pa;
  const auto oil_K = [&](double t) {
    if (sc == "warmup") return 318.15 + (kHotOil_K - 318.15) * std::min(t / 18.0, 1.0);
    if (sc == "range" && t >= ev) return 473.15;
    if (sc == "nan" && t >= ev) return std::numeric_limits<double>::quiet_NaN();
    return kHotOil_K;
  };
  const auto coolant_K = [&](double t) {
    if (sc == "warmup") return 313.15 + (kCoolant_K - 313.15) * std::min(t / 18.0, 1.0);
    return kCoolant_K;
  };
  const auto film_m = [&](double t) {
    if (sc == "starvation" && t >= ev) {
      // Collapses over 50 ms; the supply is restored kStarvation_s later, over 50 ms.
      const double w =
          std::min((t - ev) / 0.05, 1.0) - std::clamp((t - ev - kStarvation_s) / 0.05, 0.0, 1.0);
      return kNominalFilm_m + w * (kStarvedFilm_m - kNominalFilm_m);
    }
    return kNominalFilm_m;
  };
  // The encoder reads the true angle, except while its coupling slips (8 % slow).
  const double slip_from = sc == "slip" ? ev : 1e300;
  const double slip_base_deg = sc == "slip" ? speed.angle(slip_from) : 0.0;
  const auto encoder_deg = [&](double t) {
    const double a = speed.angle(t);
    if (t <= slip_from) return a;
    return slip_base_deg + 0.92 * (a - slip_base_deg);
  };

  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double speed_noise_rpm = 0.5, temp_noise_K = 0.05, film_noise = 0.02;

  // The speed sensor: its own samples (speed_rate_hz), noisy, frozen in the frozen scenario;
  // TC_EngineState carries the newest of them.
  std::vector<double> speed_samples;
  {
    const auto n = static_cast<std::int64_t>(std::floor(dur * o.speed_rate_hz + 1e-9));
    // Frozen: every sample after the one at the event repeats it.
    const auto k_frozen = static_cast<std::int64_t>(std::ceil(ev * o.speed_rate_hz - 1e-9));
    for (std::int64_t k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / o.speed_rate_hz;
      const bool frozen = sc == "frozen" && k > k_frozen;
      speed_samples.push_back(frozen ? speed_samples[static_cast<std::size_t>(k_frozen)]
                                     : speed.at(t) + speed_noise_rpm * unit(rng));
    }
  }
  const auto speed_reading = [&](double t) {
    const auto k = static_cast<std::size_t>(std::floor(t * o.speed_rate_hz + 1e-9));
    return speed_samples[std::min(k, speed_samples.size() - 1)];
  };

  // Streams. Each is sampled on its own clock; frames are merged by time.
  const auto add_stream = [&](double rate_hz, FrameKind kind) {
    if (rate_hz <= 0.0) return;
    const auto n = static_cast<std::int64_t>(std::floor(dur * rate_hz + 1e-9));
    for (std::int64_t k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / rate_hz;
      SimFrame f;
      f.time_ns = to_ns(t);
      f.kind = kind;
      switch (kind) {
        case FrameKind::kEngine:
          f.a = wrap720(o.start_crank_deg + encoder_deg(t));
          f.b = speed_reading(t);
          break;
        case FrameKind::kSpeed:
          f.b = speed_reading(t);
          break;
        case FrameKind::kPressure:
          f.a = wrap720(o.start_crank_deg + speed.angle(t));
          f.b = models::modelled_cylinder_pressure_Pa(cfg, f.a);
          break;
        case FrameKind::kFluids:
          if (sc == "dropout" && t >= ev) continue;
          f.a = oil_K(t) + temp_noise_K * unit(rng);
          f.b = coolant_K(t) + temp_noise_K * unit(rng);
          break;
        case FrameKind::kFilm:
          f.a = film_m(t) * (1.0 + film_noise * unit(rng));
          break;
        default:
          break;
      }
      s.frames.push_back(f);
    }
  };
  add_stream(o.encoder_rate_hz, FrameKind::kEngine);
  add_stream(o.speed_rate_hz, FrameKind::kSpeed);
  add_stream(o.pressure_rate_hz, FrameKind::kPressure);
  add_stream(o.fluids_rate_hz, FrameKind::kFluids);
  add_stream(o.film_rate_hz, FrameKind::kFilm);

  if (sc == "hotspot") {
    if (!cfg.sapphire.enabled) {
      throw std::invalid_argument(
          "sim: the hotspot scenario needs a sapphire cylinder "
          "([sapphire] enabled = true)");
    }
    const CameraTruth truth = camera_truth(cfg, dur, ev, o.hotspot_W_per_m2, o);
    s.hotspot_zone = truth.hot_zone;
    std::normal_distribution<double> cam_noise(0.0, cfg.sapphire.ir_noise_K);
    const auto n = static_cast<std::int64_t>(std::floor(dur * o.camera_rate_hz + 1e-9));
    for (std::int64_t k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / o.camera_rate_hz;
      std::vector<double> z = interpolate(truth, t);
      if (std::abs(t - ev) < 0.5 / o.camera_rate_hz || (k == 0 && ev <= 0.0)) {
        s.ir_zone_at_event_K = z[static_cast<std::size_t>(truth.hot_zone)];
      }
      if (k == n) s.ir_zone_at_end_K = z[static_cast<std::size_t>(truth.hot_zone)];
      for (double& v : z) v += cam_noise(rng);
      SimFrame f;
      f.time_ns = to_ns(t);
      f.kind = FrameKind::kIr;
      f.ir = static_cast<std::uint32_t>(s.ir_frames.size());
      s.ir_frames.push_back(std::move(z));
      s.frames.push_back(f);
    }
  }
  // Operator commands: resets and keep-alives, numbered 1, 2, … in time order.
  check_rate(o.keepalive_hz, 0.1, 1000.0, "keepalive_hz", true);
  std::vector<std::pair<double, bool>> commands;  // (time, reset)
  for (const double t : o.reset_s) {
    check_rate(t, 0.0, dur, "reset time (s)", false);
    commands.emplace_back(t, true);
  }
  if (o.keepalive_hz > 0.0) {
    const auto n = static_cast<std::int64_t>(std::floor(dur * o.keepalive_hz + 1e-9));
    for (std::int64_t k = 1; k <= n; ++k) {
      commands.emplace_back(static_cast<double>(k) / o.keepalive_hz, false);
    }
  }
  std::stable_sort(commands.begin(), commands.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::uint32_t sequence = 0;
  for (const auto& [t, reset] : commands) {
    SimFrame f;
    f.time_ns = to_ns(t);
    f.kind = FrameKind::kCommand;
    f.a = ++sequence;
    f.b = reset ? 1.0 : 0.0;
    s.frames.push_back(f);
    if (reset) {
      char rb[64];
      std::snprintf(rb, sizeof rb, "operator reset (sequence %u)", sequence);
      s.events.push_back({t, rb});
    }
  }
  std::stable_sort(s.frames.begin(), s.frames.end(),
                   [](const SimFrame& a, const SimFrame& b) { return a.time_ns < b.time_ns; });

  // Bus faults.
  s.faults.seed = o.seed ^ 0x9E3779B97F4A7C15ULL;
  if (sc == "bus-lost") {
    s.faults.from_s = ev;
    s.faults.to_s = ev + 1.0;
    s.faults.lost_probability = 0.10;
    s.faults.outage_from_s = ev + 1.5;
    s.faults.outage_to_s = ev + 1.5 + o.outage_s;
  } else if (sc == "bus-late") {
    s.faults.from_s = ev;
    s.faults.to_s = dur + 1.0;
    s.faults.late_probability = 0.05;
    s.faults.late_s = 1.5e-3;
  } else if (sc == "bus-duplicate") {
    s.faults.from_s = ev;
    s.faults.to_s = dur + 1.0;
    s.faults.duplicate_probability = 0.05;
  }

  // Events and the expected reaction (what the guard's configuration makes of it).
  char b[300];
  const auto event = [&](double t, const std::string& what) { s.events.push_back({t, what}); };
  if (sc == "warmup") {
    event(2.0, "ramp 500 -> 1500 rpm starts");
    event(17.0, "1500 rpm reached");
    s.expectation = "no WARN or worse (a nominal warm-up)";
  } else if (sc == "boost8") {
    s.expectation = "no SHUTDOWN (8 PSI boost at 1500 rpm)";
  } else if (sc == "starvation") {
    event(ev, "supplied film collapses 0.3 -> 0.02 um over 50 ms");
    event(ev + kStarvation_s, "supply restored (0.3 um)");
    s.expectation = "film_ratio reaches SHUTDOWN, latched until a reset after the supply is back";
  } else if (sc == "hotspot") {
    std::snprintf(b, sizeof b, "hot spot %.3g W/m2 on camera zone %d", o.hotspot_W_per_m2,
                  s.hotspot_zone);
    event(ev, b);
    s.expectation = "a sapphire quantity (surface_temperature or heating_rate) rises above OK";
  } else if (sc == "dropout") {
    event(ev, "oil temperature sensor stops");
    s.expectation = "in_oil_temperature reaches its invalid level after stale_after_s";
  } else if (sc == "frozen") {
    event(1.0, "speed ramp 1500 -> 1000 rpm starts");
    event(ev, "speed sensor freezes");
    s.expectation = "in_crank_angle invalid (encoder vs speed channel: slip) during the ramp";
  } else if (sc == "nan") {
    event(ev, "oil temperature reads NaN");
    s.expectation = "in_oil_temperature reaches its invalid level";
  } else if (sc == "range") {
    event(ev, "oil temperature reads 200 C");
    s.expectation = "in_oil_temperature reaches its invalid level";
  } else if (sc == "slip") {
    event(ev, "encoder coupling slips (reads 8 % slow)");
    s.expectation = "in_crank_angle reaches its invalid level";
  } else if (sc == "bus-lost") {
    event(ev, "10 % frame loss for 1 s");
    std::snprintf(b, sizeof b, "%.3g s without frames", o.outage_s);
    event(ev + 1.5, b);
    s.expectation = "isolated losses tolerated; the outage makes in_crank_angle invalid";
  } else if (sc == "bus-late") {
    event(ev, "5 % of the frames 1.5 ms late");
    s.expectation = "late frames refused by the counter check or seen as jumps; no SHUTDOWN";
  } else if (sc == "bus-duplicate") {
    event(ev, "5 % of the frames twice");
    s.expectation = "duplicates refused by the alive-counter check; no WARN or worse";
  }
  return s;
}

std::string session_log_text(const SimSession& s, WriteCounts* counts) {
  struct Line {
    std::int64_t t_ns;
    std::size_t frame;
  };
  std::vector<Line> lines;
  lines.reserve(s.frames.size() + s.frames.size() / 16);
  WriteCounts c;
  FaultDraw draw(s.faults);
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    const SimFrame& f = s.frames[k];
    const Fate fate = draw.next(static_cast<double>(f.time_ns) * 1e-9);
    tally(c, fate);
    for (int copy = 0; copy < fate.copies; ++copy)
      lines.push_back({f.time_ns + to_ns(fate.late_s), k});
  }
  std::stable_sort(lines.begin(), lines.end(),
                   [](const Line& a, const Line& b) { return a.t_ns < b.t_ns; });
  std::string out = rt::session_log_header();
  out += "# ringguard sim --scenario " + s.scenario + ": " + s.description + "\n";
  for (const Line& l : lines) {
    const SimFrame& f = s.frames[l.frame];
    const std::int64_t t = l.t_ns;
    switch (f.kind) {
      case FrameKind::kEngine:
        rt::append_session_line(out, 0, rt::EncoderSample{t, f.a});
        break;
      case FrameKind::kSpeed:
        rt::append_session_line(out, 0, rt::SessionChannel::kSpeed, rt::ScalarSample{t, f.b});
        break;
      case FrameKind::kPressure: {
        rt::PressureBlock p;
        p.time_ns = t;
        p.count = 1;
        p.crank_deg[0] = f.a;
        p.pressure_Pa[0] = f.b;
        rt::append_session_line(out, 0, p);
        break;
      }
      case FrameKind::kFluids:
        rt::append_session_line(out, 0, rt::SessionChannel::kOil, rt::ScalarSample{t, f.a});
        rt::append_session_line(out, 0, rt::SessionChannel::kCoolant, rt::ScalarSample{t, f.b});
        break;
      case FrameKind::kFilm:
        rt::append_session_line(out, 0, rt::SessionChannel::kFilm, rt::ScalarSample{t, f.a});
        break;
      case FrameKind::kIr: {
        const std::vector<double>& z = s.ir_frames[f.ir];
        rt::IrFrame fr;
        fr.time_ns = t;
        fr.count = static_cast<std::uint32_t>(std::min(z.size(), rt::kMaxIrZones));
        for (std::size_t i = 0; i < fr.count; ++i) fr.zone_K[i] = z[i];
        rt::append_session_line(out, 0, fr);
        break;
      }
      case FrameKind::kCommand: {
        if (f.b == 0.0) break;  // keep-alives: the session-log format has resets only
        rt::OperatorCommand cmd;
        cmd.time_ns = t;
        cmd.sequence = static_cast<std::uint32_t>(f.a);
        cmd.code = rt::CommandCode::kResetGuard;
        rt::append_session_line(out, 0, cmd);
        break;
      }
    }
  }
  if (counts != nullptr) *counts = c;
  return out;
}

std::vector<bus::LogRecord> can_records(const SimSession& s, std::int64_t t0_ns,
                                        const std::string& iface, WriteCounts* counts) {
  struct Tx {
    std::int64_t t_ns;
    bus::CanFrame frame;
  };
  std::vector<Tx> tx;
  tx.reserve(s.frames.size() * 2);
  std::uint8_t c_engine = 0, c_pressure = 0, c_temp = 0, c_film = 0, c_cmd = 0;
  const auto next = [](std::uint8_t& c) {
    const std::uint8_t v = c;
    c = static_cast<std::uint8_t>((c + 1U) & 0x0FU);
    return v;
  };
  WriteCounts c;
  FaultDraw draw(s.faults);
  const auto send = [&](std::int64_t t_ns, const bus::CanFrame& fr) {
    const Fate fate = draw.next(static_cast<double>(t_ns) * 1e-9);
    tally(c, fate);
    for (int copy = 0; copy < fate.copies; ++copy) tx.push_back({t_ns + to_ns(fate.late_s), fr});
  };
  for (const SimFrame& f : s.frames) {
    bus::CanFrame fr;
    switch (f.kind) {
      case FrameKind::kSpeed:  // in TC_EngineState
        break;
      case FrameKind::kEngine: {
        bus::EngineStateMsg m;
        m.counter = next(c_engine);
        m.crank_deg = f.a;
        m.speed_rpm = f.b;
        (void)bus::encode(m, fr);
        send(f.time_ns, fr);
        break;
      }
      case FrameKind::kPressure: {
        bus::PressuresMsg m;
        m.counter = next(c_pressure);
        m.cylinder_pressure_Pa = f.b;
        (void)bus::encode(m, fr);
        send(f.time_ns, fr);
        break;
      }
      case FrameKind::kFluids: {
        bus::TemperaturesMsg m;
        m.counter = next(c_temp);
        m.group = bus::TemperatureGroup::kFluids;
        m.oil_K = f.a;
        m.coolant_K = f.b;
        (void)bus::encode(m, fr);  // saturation (a 200 °C test value fits) is not an error here
        send(f.time_ns, fr);
        break;
      }
      case FrameKind::kFilm: {
        bus::OilFilmMsg m;
        m.counter = next(c_film);
        m.supplied_film_m = f.a;
        (void)bus::encode(m, fr);
        send(f.time_ns, fr);
        break;
      }
      case FrameKind::kIr: {
        const std::vector<double>& z = s.ir_frames[f.ir];
        for (std::size_t first = 0, k = 0; first < z.size();
             first += bus::kTemperaturesPerFrame, ++k) {
          bus::TemperaturesMsg m;
          m.counter = next(c_temp);
          m.group = bus::TemperatureGroup::kIrZones;
          m.first_index = static_cast<std::uint8_t>(first);
          for (std::size_t j = 0; j < bus::kTemperaturesPerFrame; ++j) {
            m.zone_K[j] = first + j < z.size() ? z[first + j] : bus::kNoValue;
          }
          (void)bus::encode(m, fr);
          send(f.time_ns + static_cast<std::int64_t>(k) * 50'000, fr);
        }
        break;
      }
      case FrameKind::kCommand: {
        bus::OperatorCommandMsg m;
        m.counter = next(c_cmd);
        m.command = f.b != 0.0 ? bus::OperatorCommandCode::kReset : bus::OperatorCommandCode::kNone;
        m.sequence = static_cast<std::uint32_t>(f.a);
        (void)bus::encode(m, fr);
        send(f.time_ns, fr);
        break;
      }
    }
  }
  std::stable_sort(tx.begin(), tx.end(), [](const Tx& a, const Tx& b) { return a.t_ns < b.t_ns; });
  std::vector<bus::LogRecord> out;
  out.reserve(tx.size());
  for (const Tx& t : tx) {
    bus::LogRecord r;
    r.time_ns = t0_ns + t.t_ns;
    r.set_interface(iface);
    r.frame = t.frame;
    out.push_back(r);
  }
  if (counts != nullptr) *counts = c;
  return out;
}

std::string summary_json(const SimSession& s, const WriteCounts& c) {
  const auto esc = [](const std::string& v) {
    std::string o;
    for (const char ch : v) {
      if (ch == '"' || ch == '\\') o += '\\';
      o += ch;
    }
    return o;
  };
  char b[256];
  std::string j = "{\n  \"scenario\": \"" + esc(s.scenario) + "\",\n  \"description\": \"" +
                  esc(s.description) + "\",\n";
  std::snprintf(b, sizeof b, "  \"duration_s\": %.9g,\n  \"event_s\": %.9g,\n", s.duration_s,
                s.event_s);
  j += b;
  j += "  \"expectation\": \"" + esc(s.expectation) + "\",\n  \"events\": [";
  for (std::size_t k = 0; k < s.events.size(); ++k) {
    std::snprintf(b, sizeof b, "%s{\"time_s\": %.9g, \"what\": \"", k ? ", " : "",
                  s.events[k].time_s);
    j += b + esc(s.events[k].what) + "\"}";
  }
  std::snprintf(b, sizeof b,
                "],\n  \"frames\": %zu,\n  \"lost\": %zu,\n  \"late\": %zu,\n  \"duplicated\": "
                "%zu,\n  \"ir_frames\": %zu",
                c.frames, c.lost, c.late, c.duplicated, s.ir_frames.size());
  j += b;
  if (s.hotspot_zone >= 0) {
    std::snprintf(b, sizeof b,
                  ",\n  \"hotspot_zone\": %d,\n  \"hot_zone_at_event_K\": %.6g,\n  "
                  "\"hot_zone_at_end_K\": %.6g",
                  s.hotspot_zone, s.ir_zone_at_event_K, s.ir_zone_at_end_K);
    j += b;
  }
  return j + "\n}\n";
}

}  // namespace ringguard::sim
