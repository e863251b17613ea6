// One reduced-estimator step for the optical engine's 91 ring nodes with the bore film state
// (deposition, supply, lazy evaporation, rate refresh) and wear on the bore grid (issue 6
// target: median ≤ 10 µs, p99.9 ≤ 25 µs; the composed step with the sapphire sub-step is timed
// by bench_cylinder_estimator.cpp). Each benchmark
// iteration is one step at the next crank angle of a 10 kHz loop at 1500 rpm, so the figures
// cover a whole cycle's mix of strokes and dead centres; the per-step distribution is printed
// after the run (percentiles of individually timed steps).
//   cmake --preset release
//   cmake --build --preset release --target ringguard_bench_ring_estimator
//   build/release/tests/bench/ringguard_bench_ring_estimator
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "ring_test_config.hpp"
#include "ringguard/models/cylinder_pressure.hpp"
#include "ringguard/models/ring_estimator.hpp"
#include "ringguard/offline/cycle.hpp"
#include "ringguard/offline/ring_tables.hpp"

namespace {
namespace m = ringguard::models;
namespace o = ringguard::offline;

struct Rig {
  m::EngineConfig cfg = ringguard::test::estimator_bench_config();
  m::RingTables tables;
  m::RingEstimatorData data;
  std::vector<double> film_t, bore_t;
  Rig() {
    tables = o::generate_ring_tables(cfg);
    data = o::make_ring_estimator_data(cfg);
    film_t.assign(data.geometry.nodes, 343.15);
    bore_t.assign(static_cast<std::size_t>(data.geometry.nodes) * data.geometry.bore_axial_nodes,
                  340.0);
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

void run(benchmark::State& state, bool coupled) {
  Rig& r = rig();
  m::RingEstimatorSettings s;
  s.coupled = coupled;
  const m::RingEstimatorModel model(r.tables.view(), r.data.view(), s);
  m::RingEstimator est(model);
  m::RingEstimatorInputs in;
  in.time_step_s = 1e-4;
  in.speed_rpm = 1500.0;
  in.film_temperature_K = r.film_t;
  in.bore_temperature_K = r.bore_t;
  const double dtheta = 6.0 * in.speed_rpm * in.time_step_s;
  const int steps_per_cycle = static_cast<int>(720.0 / dtheta + 0.5);
  std::vector<double> p_cyl(steps_per_cycle);
  for (int k = 0; k < steps_per_cycle; ++k)
    p_cyl[k] = m::modelled_cylinder_pressure_Pa(r.cfg, k * dtheta);
  // Warm up: three cycles so the bore film carries its periodic state.
  long k = 0;
  auto one = [&]() {
    const int j = static_cast<int>(k % steps_per_cycle);
    in.crank_deg = j * dtheta;
    in.cylinder_pressure_Pa = in.back_pressure_Pa = p_cyl[j];
    ++k;
    return est.step(in);
  };
  for (int w = 0; w < 3 * steps_per_cycle; ++w) (void)one();
  std::vector<double> us, ev;
  us.reserve(1 << 20);
  ev.reserve(1 << 20);
  long evals = 0, its = 0, n = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const m::EstimatorStatus st = one();
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(st);
    if (us.size() < us.capacity())
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (ev.size() < ev.capacity()) ev.push_back(est.local_evaluations());
    evals += est.local_evaluations();
    its += est.coupling_iterations();
    ++n;
  }
  std::sort(us.begin(), us.end());
  std::sort(ev.begin(), ev.end());
  auto q = [&](double f) { return us[static_cast<std::size_t>(f * (us.size() - 1))]; };
  auto qe = [&](double f) { return ev[static_cast<std::size_t>(f * (ev.size() - 1))]; };
  state.counters["median_us"] = q(0.5);
  state.counters["p99_us"] = q(0.99);
  state.counters["p999_us"] = q(0.999);
  state.counters["max_us"] = us.back();
  state.counters["evals_per_step"] = static_cast<double>(evals) / static_cast<double>(n);
  state.counters["coupling_its"] = static_cast<double>(its) / static_cast<double>(n);
  std::printf("%s: %zu steps timed: median %.2f us, p99 %.2f us, p99.9 %.2f us, max %.2f us\n",
              coupled ? "coupled" : "uncoupled", us.size(), q(0.5), q(0.99), q(0.999), us.back());
  std::printf("  section evaluations per step: median %.0f, p99 %.0f, p99.9 %.0f, max %.0f\n",
              qe(0.5), qe(0.99), qe(0.999), ev.back());
}

void BM_RingEstimatorStepCoupled(benchmark::State& s) { run(s, true); }
void BM_RingEstimatorStepUncoupled(benchmark::State& s) { run(s, false); }
BENCHMARK(BM_RingEstimatorStepCoupled)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_RingEstimatorStepUncoupled)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
}  // namespace
