// One online step of the sapphire thermal model with its risk index, and one IR correction,
// for the shipped optical-engine configuration's model (tools/configs/optical_engine.toml:
// 72 × 60 × 4 FE mesh, offline::sapphire_model_setup() defaults — zones, monitoring grid,
// stress points at the through-wall pairs from the thermo-elastic FE; the order comes from
// the error target, so it is printed). The model runs at its default 10 ms sub-rate of the
// 10 kHz loop, which spreads one step over the 100 loop steps of the next sub-interval
// (models/cylinder_estimator.hpp); timed here whole, as step() does it.
//   build/release/tests/bench/ringguard_bench_sapphire_risk --benchmark_repetitions=10
//     --benchmark_report_aggregates_only=true
// Setup builds the reduced model (about a minute) before timing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "config/engine_config_toml.hpp"
#include "ringguard/models/sapphire_risk.hpp"
#include "ringguard/offline/sapphire_model.hpp"
#include "ringguard/offline/thermal_loads.hpp"

namespace {
using namespace ringguard;

struct Fixture {
  offline::SapphireModel m;
  std::unique_ptr<models::SapphireRiskModel> model;
  const offline::ThermalRom& rom() const { return m.rom; }
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    const models::EngineConfig cfg =
        config::load_engine_config(RINGGUARD_SOURCE_DIR "/tools/configs/optical_engine.toml");
    x.m = offline::build_sapphire_model(
        offline::sapphire_model_setup(cfg, offline::gas_side_cycle(cfg)));
    x.model = std::make_unique<models::SapphireRiskModel>(x.m.online->view());
    const auto& g = x.m.setup.geometry;
    const auto& r = x.m.rom;
    std::printf(
        "sapphire model: mesh %d × %d × %d (%d nodes), %d inputs, intermediate %d, order %d; %d "
        "node outputs (%zu monitoring, %zu wall pairs), %d camera zones, %d stress points, %zu "
        "stress-correction entries; built in %.1f s\n",
        g.n_theta, g.n_z, g.n_r, x.m.fe->node_count(), r.zone_count, r.intermediate_order, r.order,
        static_cast<int>(r.node_output.rows()), r.surface_outputs.size(),
        r.wall_inner_outputs.size(), static_cast<int>(r.camera_output.rows()), r.stress_point_count,
        r.stress_corr_Pa_per_K.size(), x.m.build_s);
    return x;
  }();
  return f;
}

void BM_SapphireStepAndRisk(benchmark::State& state) {
  Fixture& f = fixture();
  std::vector<double> flux(static_cast<std::size_t>(f.rom().zone_count));
  for (std::size_t i = 0; i < flux.size(); ++i) flux[i] = 2e4 * (1.0 + 0.5 * std::sin(0.7 * i));
  (void)f.model->reset(333.15);
  double sink = 0.0;
  for (auto _ : state) {
    const models::SapphireStatus st = f.model->step(flux);
    benchmark::DoNotOptimize(st);
    sink += f.model->risk().index;
  }
  benchmark::DoNotOptimize(sink);
  state.counters["order"] = f.rom().order;
  state.counters["node_outputs"] = static_cast<double>(f.rom().node_output.rows());
}

void BM_SapphireCorrect(benchmark::State& state) {
  Fixture& f = fixture();
  const auto n = static_cast<std::size_t>(f.rom().camera_output.rows());
  const std::vector<double> y(n, 335.0);
  const std::vector<std::uint8_t> valid(n, 1);
  (void)f.model->reset(333.15);
  for (auto _ : state) {
    const models::SapphireStatus st = f.model->correct(y, valid);
    benchmark::DoNotOptimize(st);
  }
  state.counters["camera_zones"] = static_cast<double>(n);
}

BENCHMARK(BM_SapphireStepAndRisk)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SapphireCorrect)->Unit(benchmark::kMicrosecond);
}  // namespace
