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

# The full cycle solve (issue 4 target ≤ 5 s per cycle at 91 × 101 × 0.5°): a plain program.
add_executable(ringguard_bench_cycle bench_cycle.cpp)
target_link_libraries(ringguard_bench_cycle PRIVATE ringguard::offline ringguard::config)
target_compile_definitions(ringguard_bench_cycle PRIVATE RINGGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ringguard_warnings(ringguard_bench_cycle)

# The online sapphire thermal step + risk index at the default order and grid (its setup
# builds the reduced model offline, hence ringguard::offline).
add_executable(ringguard_bench_sapphire_risk bench_sapphire_risk.cpp)
target_link_libraries(ringguard_bench_sapphire_risk PRIVATE ringguard::offline ringguard::config
                                                            benchmark::benchmark_main)
target_compile_definitions(ringguard_bench_sapphire_risk PRIVATE
                           RINGGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ringguard_warnings(ringguard_bench_sapphire_risk)

# One reduced ring-estimator step, 91 nodes with bore state (issue 6: median ≤ 10 µs,
# p99.9 ≤ 25 µs); the table setup runs the generator, hence ringguard::offline.
add_executable(ringguard_bench_ring_estimator bench_ring_estimator.cpp)
target_link_libraries(ringguard_bench_ring_estimator PRIVATE ringguard::offline benchmark::benchmark_main)
target_include_directories(ringguard_bench_ring_estimator PRIVATE ${PROJECT_SOURCE_DIR}/tests/helpers)
ringguard_warnings(ringguard_bench_ring_estimator)

# The estimator step as the loop runs it (issue 6 "Speed"): the ring alone and with the
# sapphire thermal sub-step composed in (CylinderEstimator), at a 1 ms and the default 10 ms
# thermal model, percentiles over 100 000 individually timed steps; and the 10 ms sub-rate's
# accuracy against 1 ms. A plain program; setup builds two reduced thermal models.
add_executable(ringguard_bench_cylinder_estimator bench_cylinder_estimator.cpp)
target_link_libraries(ringguard_bench_cylinder_estimator PRIVATE ringguard::offline
                                                                ringguard::config)
target_include_directories(ringguard_bench_cylinder_estimator PRIVATE
                           ${PROJECT_SOURCE_DIR}/tests/helpers)
target_compile_definitions(ringguard_bench_cylinder_estimator PRIVATE
                           RINGGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ringguard_warnings(ringguard_bench_cylinder_estimator)

# The real-time loop on the wall clock (issue 7): step compute time and wake-up latency at the
# configured period and SCHED_FIFO priority, next to cyclictest (rt-tests) at the same. A
# plain program; needs an artefact (its header says how to make one).
add_executable(ringguard_bench_loop_latency bench_loop_latency.cpp)
target_link_libraries(ringguard_bench_loop_latency PRIVATE ringguard::rt ringguard::config)
target_compile_definitions(ringguard_bench_loop_latency PRIVATE
                           RINGGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
ringguard_warnings(ringguard_bench_loop_latency)

# The bus room (issue 8).
include(${CMAKE_CURRENT_SOURCE_DIR}/bench_bus_can.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench_bus_dds.cmake)
