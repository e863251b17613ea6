# DDS benchmarks (issue 8): ring-film publish → receive latency on lo between two processes
# (the program spawns itself as the pong), then ddsperf ping/pong on the same machine with the
# same loopback configuration (CYCLONEDDS_URI). A plain program; never a test:
#   build/release/tests/bench/ringguard_bench_dds_latency [samples]
add_executable(ringguard_bench_dds_latency ${CMAKE_CURRENT_SOURCE_DIR}/bench_dds_latency.cpp)
target_link_libraries(ringguard_bench_dds_latency PRIVATE ringguard::bus_dds
                                                          ringguard_dds_test_support)
ringguard_warnings(ringguard_bench_dds_latency)
