# CAN benchmarks (issue 8): a plain program printing codec and candump figures, and with an
# interface argument encode + SocketCAN send rate (run it inside the CAN microVM:
# tests/hil/run-in-vm -- build/<dir>/tests/bench/ringguard_bench_can vcan0).
add_executable(ringguard_bench_can bench_can.cpp)
target_link_libraries(ringguard_bench_can PRIVATE ringguard::bus)
ringguard_warnings(ringguard_bench_can)
