# Benchmarks (Google Benchmark). Never run as tests. Figures as JSON:
#   build/release/tests/bench/ringguard_bench --benchmark_format=json
find_package(benchmark REQUIRED)
add_executable(ringguard_bench
  bench_kinematics.cpp
  bench_greenwood_tripp.cpp
  bench_ring_section.cpp
)
target_link_libraries(ringguard_bench PRIVATE ringguard::models benchmark::benchmark_main)
ringguard_warnings(ringguard_bench)
