// One prescribed-load section solve at 101 nodes to 1e-6 (issue 3 target: median ≤ 20 µs).
//   build/release/tests/bench/ringguard_bench --benchmark_filter=Section
//     --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "ringguard/models/ring_section.hpp"

namespace {
using namespace ringguard::models;

SectionInputs optical_section(double speed, double load, double supply, PressureBoundary bc) {
  SectionInputs in;
  in.profile = FaceProfile::barrel(1.2e-3, 6e-6, 0.05e-3);
  in.ring_velocity_m_per_s = -speed;
  in.viscosity_Pa_s = 0.0105;
  in.contact = {0.2e-6, 0.04, 1e-3, composite_modulus_Pa(210e9, 0.3, 345e9, 0.27)};
  in.pressure_top_Pa = 1.5e5;
  in.pressure_bottom_Pa = 0.3e5;
  in.applied_load_N_per_m = load;
  in.supplied_film_m = supply;
  in.boundary = bc;
  in.nodes = 101;
  in.tolerance = 1e-6;
  return in;
}

void run(benchmark::State& state, const SectionInputs& in) {
  gt_tables_init();
  RingSectionSolver solver;
  SectionResult r;
  int iterations = 0;
  for (auto _ : state) {
    const SectionStatus st = solver.solve_load(in, r);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(r.h_min_m);
    iterations = r.iterations;
  }
  state.counters["film_evaluations"] = iterations;
}

void BM_SectionFloodedMidStroke(benchmark::State& s) {
  run(s, optical_section(7.0, 400.0, 0.0, PressureBoundary::kHalfSommerfeld));
}
void BM_SectionFloodedMixedNearTdc(benchmark::State& s) {
  run(s, optical_section(0.4, 1500.0, 0.0, PressureBoundary::kHalfSommerfeld));
}
void BM_SectionFloodedReynolds(benchmark::State& s) {
  run(s, optical_section(7.0, 400.0, 0.0, PressureBoundary::kReynolds));
}
void BM_SectionStarvedMixed(benchmark::State& s) {
  run(s, optical_section(2.0, 1500.0, 0.15e-6, PressureBoundary::kHalfSommerfeld));
}
BENCHMARK(BM_SectionFloodedMidStroke)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SectionFloodedMixedNearTdc)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SectionFloodedReynolds)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SectionStarvedMixed)->Unit(benchmark::kMicrosecond);
}  // namespace
