// Greenwood–Tripp F_n: the RT table against the exact evaluation, and eq. (11) per node.
// λ sweeps [0, 8) so both the ln F table and the asymptotic tail are timed.
#include <benchmark/benchmark.h>

#include "ringguard/models/greenwood_tripp.hpp"

namespace {

namespace gt = ringguard::models;

double next_lambda(double lambda) {
  lambda += 0.0137;
  return lambda >= 8.0 ? lambda - 8.0 : lambda;
}

void BM_GtF52Fast(benchmark::State& state) {
  gt::gt_tables_init();
  double lambda = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gt::gt_f52(lambda));
    lambda = next_lambda(lambda);
  }
}
BENCHMARK(BM_GtF52Fast);

void BM_GtF2Fast(benchmark::State& state) {
  gt::gt_tables_init();
  double lambda = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gt::gt_f2(lambda));
    lambda = next_lambda(lambda);
  }
}
BENCHMARK(BM_GtF2Fast);

void BM_GtF52Exact(benchmark::State& state) {
  double lambda = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gt::gt_f52_exact(lambda));
    lambda = next_lambda(lambda);
  }
}
BENCHMARK(BM_GtF52Exact);

void BM_GtF2Exact(benchmark::State& state) {
  double lambda = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gt::gt_f2_exact(lambda));
    lambda = next_lambda(lambda);
  }
}
BENCHMARK(BM_GtF2Exact);

void BM_GtAsperityPressure(benchmark::State& state) {
  gt::gt_tables_init();
  const gt::AsperityContact c{0.2e-6, 0.04, 1e-3,
                              gt::composite_modulus_Pa(210e9, 0.3, 345e9, 0.27)};
  double lambda = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gt::asperity_pressure(c, lambda * c.sigma_m));
    lambda = next_lambda(lambda);
  }
}
BENCHMARK(BM_GtAsperityPressure);

}  // namespace
