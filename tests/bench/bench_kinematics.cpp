#include <benchmark/benchmark.h>

#include "ringguard/models/kinematics.hpp"

namespace {
void BM_PistonMotion(benchmark::State& state) {
  const ringguard::models::CrankGeometry g{0.045, 0.1692, 0.0012};
  double deg = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ringguard::models::piston_motion(g, deg, 157.0));
    deg += 0.37;
    if (deg > 720.0) deg -= 720.0;
  }
}
BENCHMARK(BM_PistonMotion);
}  // namespace
