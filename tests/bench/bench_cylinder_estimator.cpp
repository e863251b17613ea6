// The estimator step of the real-time loop, timed step by step (issue 6 "Speed": median
// ≤ 10 µs, p99.9 ≤ 25 µs for 91 nodes with the bore state and the thermal sub-step):
//   1. the ring alone (RingEstimator::step, bore temperatures held);
//   2. the composed step (CylinderEstimator::step) with the optical engine's sapphire model
//      built at a 1 ms step (order and sizes printed) — ring + one thermal phase per step, 10
//      phases per thermal step;
//   3. the same at the default 10 ms step (offline::ThermalRomOptions::step_s; 100 phases),
//      and what that sub-rate costs in accuracy against 1 ms: both composed objects driven
//      with the same ring inputs and a fixed measured film temperature (so the friction
//      history is identical), compared at every 10 ms (bore node temperatures, risk index).
// Both models keep the default camera period (40 ms: 40 steps of 1 ms, 4 of 10 ms).
// Each run: 3 warm-up cycles, then ≥ 100 000 steps at 10 kHz through consecutive crank angles
// (1500 rpm: 125 cycles), each step timed alone (steady_clock); percentiles and a histogram.
// A plain program (setup builds the ring tables and two reduced thermal models: minutes):
//   cmake --preset release
//   cmake --build --preset release --target ringguard_bench_cylinder_estimator
//   build/release/tests/bench/ringguard_bench_cylinder_estimator [steps]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

#include "config/engine_config_toml.hpp"
#include "ring_test_config.hpp"
#include "ringguard/models/cylinder_estimator.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_tables.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_loads.hpp"

namespace {
namespace m = ringguard::models;
namespace o = ringguard::offline;
using Clock = std::chrono::steady_clock;

void report(const char* what, std::vector<double>& us, double extra_evals) {
  std::sort(us.begin(), us.end());
  auto q = [&](double f) {
    return us[static_cast<std::size_t>(f * static_cast<double>(us.size() - 1))];
  };
  std::printf(
      "%s: %zu steps: min %.2f  p10 %.2f  median %.2f  p90 %.2f  p99 %.2f  p99.9 %.2f  "
      "max %.2f us",
      what, us.size(), us.front(), q(0.1), q(0.5), q(0.9), q(0.99), q(0.999), us.back());
  if (extra_evals > 0.0) std::printf("  (%.1f section evaluations per step)", extra_evals);
  std::printf("\n  histogram (us: share):");
  const double edges[] = {2, 4, 6, 8, 10, 12, 15, 20, 25, 50, 100, 1e9};
  std::size_t i = 0;
  double lo = 0.0;
  for (double e : edges) {
    std::size_t c = 0;
    while (i < us.size() && us[i] < e) ++i, ++c;
    if (c > 0) std::printf(" [%g,%g) %.3f%%", lo, e < 1e8 ? e : INFINITY, 100.0 * c / us.size());
    lo = e;
  }
  std::printf("\n");
}

using Drive = ringguard::test::CycleDrive;

// The coupling of a built sapphire model: zones (mesh z → bore z), the gas-side inputs, the
// monitoring grid on the bore as the ring's temperature grid.
struct Coupling {
  std::vector<double> theta, z, fixed;
  std::vector<int> node;
  m::CylinderCouplingView view;
  Coupling(const m::EngineConfig& cfg, const o::SapphireModel& sm, const m::SapphireRomView& v) {
    const auto& g = sm.setup.geometry;
    const int n_surface = g.n_theta * (g.n_z + 1);
    std::map<int, std::map<int, int>> by_z;  // j_z → i_theta → node output
    for (int k : sm.rom.surface_outputs) {
      const int fe = v.node_fe_index[static_cast<std::size_t>(k)];
      if (fe < n_surface) by_z[fe / g.n_theta][fe % g.n_theta] = k;
    }
    const double top = cfg.sapphire.top_end_z_m;
    for (const auto& [j, row] : by_z) {
      z.push_back(top + sm.fe->node_z_m(j));
      if (theta.empty()) {
        for (const auto& [i, k] : row) theta.push_back(sm.fe->node_theta_rad(i));
      }
      for (const auto& [i, k] : row) node.push_back(k);
    }
    fixed.assign(sm.gas_zone_flux_W_per_m2.data(),
                 sm.gas_zone_flux_W_per_m2.data() + sm.gas_zone_flux_W_per_m2.size());
    view.zone_columns = sm.setup.zones.n_theta;
    view.zone_rows = sm.setup.zones.n_z;
    view.zone_theta0_rad = sm.setup.zones.theta_start_rad;
    view.zone_z_top_m = top + sm.setup.zones.z_min_m;
    view.zone_z_bottom_m = top + sm.setup.zones.z_max_m;
    view.friction_to_bore_fraction = cfg.sapphire.friction_to_bore_fraction;
    view.fixed_zone_flux_W_per_m2 = fixed;
    view.grid_theta_rad = theta;
    view.grid_z_m = z;
    view.grid_node = node;
    view.loop_step_s = 1e-4;
  }
};

o::SapphireModel build(const m::EngineConfig& cfg, double step_s) {
  o::SapphireModelOptions opt;
  const double camera_period_s = opt.rom.camera_period_steps * opt.rom.step_s;
  opt.rom.step_s = step_s;
  opt.rom.camera_period_steps = static_cast<int>(std::lround(camera_period_s / step_s));
  o::SapphireModel sm =
      o::build_sapphire_model(o::sapphire_model_setup(cfg, o::gas_side_cycle(cfg), opt));
  std::printf(
      "sapphire model at step %.0f ms%s: order %d, %d inputs, %ld node outputs, %ld camera "
      "zones (a frame every %d steps), %d stress points (%d rows); built in %.1f s\n",
      1e3 * step_s, step_s == o::ThermalRomOptions{}.step_s ? " (the default)" : "", sm.rom.order,
      sm.rom.zone_count + 4, static_cast<long>(sm.rom.node_output.rows()),
      static_cast<long>(sm.rom.camera_output.rows()), sm.rom.camera_period_steps,
      sm.rom.stress_point_count, 3 * sm.rom.stress_point_count, sm.build_s);
  return sm;
}
}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::max(1000L, std::atol(argv[1])) : 100000L;
  m::EngineConfig cfg = ringguard::config::load_engine_config(RINGGUARD_SOURCE_DIR
                                                              "/tools/configs/optical_engine.toml");
  cfg.numerics.nodes_across = 31;  // table generation speed only; the step cost is the same
  const m::RingTables tables = o::generate_ring_tables(cfg);
  const m::RingEstimatorData data = o::make_ring_estimator_data(cfg);
  const m::RingEstimatorModel ring_model(tables.view(), data.view());
  if (!ring_model.ok()) {
    std::fprintf(stderr, "%s\n", ring_model.error().c_str());
    return 1;
  }
  const int n = ring_model.nodes();
  std::printf("ring: %d nodes, %d bore cells, tables %.2f MiB\n", n,
              ring_model.geometry().bore_axial_nodes, tables.bytes() / 1048576.0);
  const long warm = 3 * 800;
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(steps));

  {  // 1. The ring alone.
    m::RingEstimator est(ring_model);
    Drive d(cfg);
    std::vector<double> film(static_cast<std::size_t>(n), 343.15);
    std::vector<double> bore(static_cast<std::size_t>(n) * ring_model.geometry().bore_axial_nodes,
                             340.0);
    long evals = 0;
    for (long s = 0; s < warm + steps; ++s) {
      m::RingEstimatorInputs in = d.next();
      in.film_temperature_K = film;
      in.bore_temperature_K = bore;
      const auto t0 = Clock::now();
      const m::EstimatorStatus st = est.step(in);
      const auto t1 = Clock::now();
      if (st == m::EstimatorStatus::kInvalidInput) return 2;
      if (s >= warm) {
        us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        evals += est.local_evaluations();
      }
    }
    report("ring step alone", us, static_cast<double>(evals) / steps);
  }

  const o::SapphireModel sm1 = build(cfg, 1e-3);
  const m::SapphireRomView v1 = sm1.online->view();
  const Coupling c1(cfg, sm1, v1);
  // The composed step timed alone, over the same drive; `start_state`: first set the model's
  // state to its uniform coordinates (≈ T_ref + 1 K).
  const auto time_composed = [&](const m::SapphireRomView& v, const Coupling& c,
                                 const o::SapphireModel* start_state, const char* label) {
    m::CylinderEstimator cyl(ring_model, v, c.view);
    if (!cyl.ok()) {
      std::fprintf(stderr, "%s\n", cyl.error().c_str());
      return 1;
    }
    if (start_state != nullptr)
      (void)cyl.thermal().set_state(start_state->online->view().uniform_coords);
    Drive d(cfg);
    us.clear();
    for (long s = 0; s < warm + steps; ++s) {
      m::CylinderEstimatorInputs in;
      in.ring = d.next();
      const auto t0 = Clock::now();
      const m::CylinderStatus st = cyl.step(in);
      const auto t1 = Clock::now();
      if (st.ring == m::EstimatorStatus::kInvalidInput) return 2;
      if (s >= warm) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    report(label, us, 0.0);
    return 0;
  };
  // 2. Composed, 1 ms model.
  if (const int rc =
          time_composed(v1, c1, &sm1, "composed step, thermal model at 1 ms (10 phases)")) {
    return rc;
  }
  const o::SapphireModel sm10 = build(cfg, 1e-2);
  const m::SapphireRomView v10 = sm10.online->view();
  const Coupling c10(cfg, sm10, v10);
  // 3. Composed, 10 ms model (the default): timing, then accuracy against the 1 ms model.
  if (const int rc = time_composed(v10, c10, nullptr,
                                   "composed step, thermal model at 10 ms (100 phases, default)")) {
    return rc;
  }
  {  // Accuracy of the 10 ms sub-rate: identical friction history (fixed film temperature).
    m::CylinderEstimator a(ring_model, v1, c1.view), b(ring_model, v10, c10.view);
    (void)a.thermal().reset(sm1.design_steady_K.mean());
    (void)b.thermal().reset(sm1.design_steady_K.mean());
    Drive d(cfg);
    std::vector<double> film(static_cast<std::size_t>(n), 343.15);
    // At the end of loop step s with (s + 1) % 10 = 0, a has just committed the state of
    // model time (s + 1)·0.1 ms − 1 ms; with (s + 1) % 100 = 0, b that of (s + 1)·0.1 ms −
    // 10 ms: b is compared with a's snapshot of 90 loop steps earlier (the same model time).
    const std::size_t grid = c1.theta.size() * c1.z.size();
    std::vector<std::vector<double>> snap(10, std::vector<double>(grid + 1, 0.0));
    double max_dt = 0.0, max_dr = 0.0, max_rise = 0.0, max_risk = 0.0;
    const double t_start = a.bore_temperature_K(0.0, c1.z[c1.z.size() / 2]);
    auto sample = [&](const m::CylinderEstimator& e, std::vector<double>& out) {
      std::size_t q = 0;
      for (double th : c1.theta) {
        for (double z : c1.z) out[q++] = e.bore_temperature_K(th, z);
      }
      out[grid] = e.thermal().risk().index;
    };
    std::vector<double> now(grid + 1);
    for (long s = 0; s < steps; ++s) {
      m::CylinderEstimatorInputs in;
      in.ring = d.next();
      in.measured_film_temperature_K = film;
      (void)a.step(in);
      (void)b.step(in);
      if ((s + 1) % 10 != 0) continue;
      const auto slot = static_cast<std::size_t>(((s + 1) / 10) % 10);
      sample(a, snap[slot]);
      if ((s + 1) % 100 == 0 && s > 200) {
        const auto& then = snap[(slot + 1) % 10];  // 9 snapshots = 90 steps ago
        sample(b, now);
        for (std::size_t q = 0; q < grid; ++q) {
          max_dt = std::max(max_dt, std::abs(now[q] - then[q]));
          max_rise = std::max(max_rise, then[q] - t_start);
        }
        max_dr = std::max(max_dr, std::abs(now[grid] - then[grid]));
        max_risk = std::max(max_risk, then[grid]);
      }
    }
    std::printf(
        "10 ms vs 1 ms thermal model over %.1f s of identical friction history, at the "
        "same model times: max |ΔT| on the bore grid %.4f K (largest rise %.3f K), max "
        "|Δ risk index| %.2e (risk index up to %.4f)\n",
        steps * 1e-4, max_dt, max_rise, max_dr, max_risk);
  }
  return 0;
}
